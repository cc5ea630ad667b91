// Path search + convex decomposition. The decomposition grows one polyhedron per path
// segment by greedy half-space cutting (in the spirit of Liu et al.'s safe flight
// corridors): obstacle voxels are visited nearest-to-the-segment first; each one not yet
// cut off gets the plane through its cube's support point facing the segment, so the
// whole voxel cube is excluded, the segment and the keep points stay inside, and the
// polyhedron reaches as far as the obstacles allow instead of forming a thin tube.
#include "am_mapping/corridor_builder.h"

#include <Eigen/Geometry>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "am_mapping/jps.h"
#include "am_mapping/voxel_grid.h"

namespace am_mapping {

const char* toString(CorridorStatus status) {
  switch (status) {
    case CorridorStatus::kSuccess: return "success";
    case CorridorStatus::kStartOutOfBounds: return "start out of bounds";
    case CorridorStatus::kGoalOutOfBounds: return "goal out of bounds";
    case CorridorStatus::kStartOccupied: return "start occupied";
    case CorridorStatus::kGoalOccupied: return "goal occupied";
    case CorridorStatus::kUnreachable: return "unreachable";
    case CorridorStatus::kTimeout: return "timeout";
    case CorridorStatus::kDecompositionFailed: return "decomposition failed";
  }
  return "unknown";
}

const char* toString(SearchMethod method) {
  switch (method) {
    case SearchMethod::kJps: return "jps";
    case SearchMethod::kOmplRrtConnect: return "rrt_connect";
    case SearchMethod::kOmplInformedRrtStar: return "informed_rrt_star";
  }
  return "unknown";
}

bool searchMethodFromString(const std::string& name, SearchMethod* out) {
  for (SearchMethod m : {SearchMethod::kJps, SearchMethod::kOmplRrtConnect, SearchMethod::kOmplInformedRrtStar})
    if (name == toString(m)) {
      *out = m;
      return true;
    }
  return false;
}

std::string CorridorConfig::validate() const {
  std::ostringstream why;
  if (!(inflation_radius >= 0.0)) why << "inflation_radius must be >= 0 (got " << inflation_radius << "); ";
  if (!(local_box_half_size > 0.0)) why << "local_box_half_size must be > 0 (got " << local_box_half_size << "); ";
  if (!(shrink_distance >= 0.0)) why << "shrink_distance must be >= 0 (got " << shrink_distance << "); ";
  if (!(ompl_time_limit_s > 0.0)) why << "ompl_time_limit_s must be > 0 (got " << ompl_time_limit_s << "); ";
  if (!(jps_time_limit_s > 0.0)) why << "jps_time_limit_s must be > 0 (got " << jps_time_limit_s << "); ";
  if (jps_coarse_factor < 1 || jps_coarse_factor > 16)
    why << "jps_coarse_factor must be in 1 .. 16 (got " << jps_coarse_factor << "); ";
  return why.str();
}

// Derived grids of one map revision, shared by every build() on that map.
struct CorridorBuilder::Cache {
  std::mutex mutex;
  uint64_t revision{0};
  std::shared_ptr<const VoxelGrid> occupied, inflated, surface;
  std::shared_ptr<const FreeComponents> components;  ///< of `inflated`
  std::shared_ptr<const JpsGrid> jps;                ///< `inflated`, prepared for jpsSearch
  std::shared_ptr<const JpsGrid> coarse;  ///< coarsenFree(inflated), when the search is guided
};

namespace {
constexpr int64_t kGuidedMinCells = 1000000;  // smaller grids: the exact search is fast anyway
}  // namespace

CorridorBuilder::CorridorBuilder(const CorridorConfig& config) : config_(config), cache_(std::make_shared<Cache>()) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("CorridorConfig: " + why);
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fmt(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// True when the straight segment a-b only crosses free cells of g (sampled at a third of
// a cell, which cannot skip a whole cell).
bool lineFree(const VoxelGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double len = (b - a).norm();
  const int n = std::max(1, int(std::ceil(len / (g.resolution / 3.0))));
  for (int i = 0; i <= n; ++i)
    if (g.blockedAt(a + (b - a) * (double(i) / n))) return false;
  return true;
}

// Nearest free cell of `inflated` reachable from p by a straight line through cells that
// are free in `occupied`, within max_dist (m). Lets a start or goal that lies inside the
// inflation margin (but not in an obstacle) leave it.
bool escapePoint(const VoxelGrid& occupied, const VoxelGrid& inflated, const Eigen::Vector3d& p, double max_dist,
                 Eigen::Vector3d* out) {
  const Eigen::Vector3i c = inflated.cellAt(p);
  const int r = int(std::ceil(max_dist / inflated.resolution)) + 1;
  double best = max_dist * max_dist;
  bool found = false;
  for (int z = -r; z <= r; ++z)
    for (int y = -r; y <= r; ++y)
      for (int x = -r; x <= r; ++x) {
        const Eigen::Vector3i q = c + Eigen::Vector3i(x, y, z);
        if (inflated.blocked(q)) continue;
        const Eigen::Vector3d qc = inflated.centre(q);
        const double d2 = (qc - p).squaredNorm();
        if (d2 >= best || !lineFree(occupied, p, qc)) continue;
        best = d2;
        *out = qc;
        found = true;
      }
  return found;
}

Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& q) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 < 1e-18) return a;
  return a + ab * std::clamp((q - a).dot(ab) / l2, 0.0, 1.0);
}

// Closest point of conv(pts) to q (Frank-Wolfe with exact line search; the result only
// steers a plane normal, the plane itself is then checked exactly).
Eigen::Vector3d closestOnHull(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q) {
  Eigen::Vector3d x = pts[0];
  for (const auto& p : pts)
    if ((p - q).squaredNorm() < (x - q).squaredNorm()) x = p;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d grad = x - q;
    const Eigen::Vector3d* s = &pts[0];
    for (const auto& p : pts)
      if (grad.dot(p) < grad.dot(*s)) s = &p;
    const Eigen::Vector3d dir = x - *s;
    const double gap = grad.dot(dir);
    if (gap < 1e-12) break;
    const double gamma = std::clamp(gap / dir.squaredNorm(), 0.0, 1.0);
    x -= gamma * dir;
  }
  return x;
}

struct Voxel {
  double d2;
  Eigen::Vector3d c;
};

// One polyhedron around segment a-b that also contains `keep`. Empty reason on success.
std::string growPolyhedron(const VoxelGrid& surface, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                           double box_half, double keep_margin, Polyhedron* out) {
  std::vector<Eigen::Vector3d> seeds = {a, b};
  seeds.insert(seeds.end(), keep.begin(), keep.end());
  Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  for (const auto& k : keep) {
    lo = lo.cwiseMin(k);
    hi = hi.cwiseMax(k);
  }
  lo = (lo.array() - box_half).matrix().cwiseMax(bmin);
  hi = (hi.array() + box_half).matrix().cwiseMin(bmax);
  Polyhedron poly = Polyhedron::fromBox(lo, hi);
  for (const auto& s : seeds)
    if (!poly.contains(s, keep_margin)) return "point " + fmt(s) + " lies outside the map bounds (or within the shrink distance of them)";

  const double h = 0.5 * surface.resolution;
  const Eigen::Vector3i c0 = surface.cellAt((lo.array() - h).matrix()).cwiseMax(Eigen::Vector3i::Zero());
  const Eigen::Vector3i c1 = surface.cellAt((hi.array() + h).matrix()).cwiseMin(surface.size - Eigen::Vector3i::Ones());
  std::vector<Voxel> voxels;
  for (int z = c0.z(); z <= c1.z(); ++z)
    for (int y = c0.y(); y <= c1.y(); ++y) {
      const int64_t row = surface.index({0, y, z});
      for (int x = c0.x(); x <= c1.x(); ++x) {
        if (!surface.cells[size_t(row + x)]) continue;
        const Eigen::Vector3d q = surface.centre({x, y, z});
        voxels.push_back({(q - closestOnSegment(a, b, q)).squaredNorm(), q});
      }
    }
  auto excludedBy = [h](const Polyhedron& p, int first_face, const Eigen::Vector3d& c) {
    // Cut off when a single face leaves the whole voxel cube outside.
    for (int f = first_face; f < p.numFaces(); ++f) {
      const Eigen::Vector3d n = p.A.row(f).transpose();
      if (n.dot(c) - h * n.cwiseAbs().sum() >= p.b(f) - 1e-9) return true;
    }
    return false;
  };
  // Nearest first, in chunks: after each chunk the voxels that the new planes already cut
  // off are dropped, so only a small part of a large box is ever sorted.
  const size_t kChunk = 1024;
  size_t begin = 0;
  int faces_seen = 0;
  while (begin < voxels.size()) {
    size_t end = std::min(voxels.size(), begin + kChunk);
    auto by_d2 = [](const Voxel& u, const Voxel& v) { return u.d2 < v.d2; };
    if (end < voxels.size()) std::nth_element(voxels.begin() + long(begin), voxels.begin() + long(end), voxels.end(), by_d2);
    std::sort(voxels.begin() + long(begin), voxels.begin() + long(end), by_d2);
    for (size_t vi = begin; vi < end; ++vi) {
      const Voxel& v = voxels[vi];
      if (excludedBy(poly, 0, v.c)) continue;
      bool placed = false;
      for (int attempt = 0; attempt < 2 && !placed; ++attempt) {
        const Eigen::Vector3d foot = attempt == 0 ? closestOnSegment(a, b, v.c) : closestOnHull(seeds, v.c);
        Eigen::Vector3d n = v.c - foot;
        if (n.norm() < 1e-9) continue;
        n.normalize();
        const double d = n.dot(v.c) - h * n.cwiseAbs().sum();  // the cube's support towards the seeds
        bool ok = true;
        for (const auto& s : seeds)
          if (n.dot(s) > d - keep_margin) {
            ok = false;
            break;
          }
        if (!ok) continue;
        poly.addHalfSpace(n, d);
        placed = true;
      }
      if (!placed) {
        const bool on_path = (v.c - closestOnSegment(a, b, v.c)).cwiseAbs().maxCoeff() <= h + 1e-9;
        return std::string(on_path ? "path segment " : "keep points with segment ") + fmt(a) + " - " + fmt(b) +
               " cannot be separated from the occupied voxel at " + fmt(v.c);
      }
    }
    begin = end;
    if (poly.numFaces() > faces_seen && begin < voxels.size()) {
      // Drop what the planes added since the last filtering already exclude.
      const int from = faces_seen;
      auto keep_end = std::remove_if(voxels.begin() + long(begin), voxels.end(),
                                     [&](const Voxel& v) { return excludedBy(poly, from, v.c); });
      voxels.erase(keep_end, voxels.end());
      faces_seen = poly.numFaces();
    }
  }
  poly.seed = 0.5 * (a + b);
  *out = std::move(poly);
  return "";
}

// Removes points that lie on the line through their neighbours.
std::vector<Eigen::Vector3d> dropCollinear(const std::vector<Eigen::Vector3d>& p) {
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector3d> out = {p[0]};
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const Eigen::Vector3d u = p[i] - out.back(), w = p[i + 1] - p[i];
    if (u.norm() < 1e-9) continue;
    if (u.cross(w).norm() > 1e-9 * u.norm() * w.norm() || u.dot(w) < 0) out.push_back(p[i]);
  }
  out.push_back(p.back());
  return out;
}

// Greedy line-of-sight shortcut over the points [first, last] (inclusive).
std::vector<Eigen::Vector3d> shortcut(const VoxelGrid& g, const std::vector<Eigen::Vector3d>& p) {
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector3d> out = {p[0]};
  size_t i = 0;
  while (i + 1 < p.size()) {
    size_t j = p.size() - 1;
    while (j > i + 1 && !lineFree(g, p[i], p[j])) --j;
    out.push_back(p[j]);
    i = j;
  }
  return out;
}

bool omplSearch(const VoxelGrid& g, const Eigen::Vector3d& s, const Eigen::Vector3d& t, SearchMethod method,
                double time_limit, std::vector<Eigen::Vector3d>* path) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    bounds.setLow(a, g.offset(a) * g.resolution);
    bounds.setHigh(a, (g.offset(a) + g.size(a)) * g.resolution);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&g](const ob::State* st) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
    return !g.blockedAt(Eigen::Vector3d(v->values[0], v->values[1], v->values[2]));
  });
  // Motion checks every third of a cell (the resolution is a fraction of the extent).
  si->setStateValidityCheckingResolution(g.resolution / 3.0 / space->getMaximumExtent());
  si->setup();
  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (int a = 0; a < 3; ++a) {
    start[a] = s(a);
    goal[a] = t(a);
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, g.resolution * 0.5);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ob::PlannerPtr planner;
  if (method == SearchMethod::kOmplInformedRrtStar) {
    planner = std::make_shared<og::InformedRRTstar>(si);
  } else {
    planner = std::make_shared<og::RRTConnect>(si);
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(time_limit);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return false;
  auto* sol = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathSimplifier(si).shortcutPath(*sol);
  path->clear();
  for (std::size_t i = 0; i < sol->getStateCount(); ++i) {
    const auto* v = sol->getState(i)->as<ob::RealVectorStateSpace::StateType>();
    path->emplace_back(v->values[0], v->values[1], v->values[2]);
  }
  path->front() = s;
  path->back() = t;
  return true;
}

}  // namespace

void CorridorBuilder::refresh(Cache& cache, const OccupancyMap& map, double inflation_radius, int coarse_factor) {
  if (cache.occupied && cache.revision == map.revision()) return;
  cache.occupied = map.occupancyGrid();
  cache.inflated = std::make_shared<VoxelGrid>(inflate(*cache.occupied, inflation_radius));
  cache.surface = std::make_shared<VoxelGrid>(surfaceCells(*cache.occupied));
  cache.components = std::make_shared<FreeComponents>(*cache.inflated);
  cache.jps = std::make_shared<JpsGrid>(*cache.inflated);
  cache.coarse.reset();
  if (coarse_factor > 1 && cache.inflated->numCells() > kGuidedMinCells)
    cache.coarse = std::make_shared<JpsGrid>(coarsenFree(*cache.inflated, coarse_factor));
  cache.revision = map.revision();
}

void CorridorBuilder::prepare(const OccupancyMap& map) const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  refresh(*cache_, map, config_.inflation_radius, config_.jps_coarse_factor);
}

CorridorResult CorridorBuilder::build(const OccupancyMap& map, const CorridorRequest& req) const {
  CorridorResult res;
  const auto t0 = Clock::now();
  auto fail = [&](CorridorStatus st, const std::string& why) {
    res.status = st;
    res.reason = why;
    res.polyhedra.clear();
    res.junctions.clear();
    return res;
  };

  // Derived grids, once per map revision.
  std::shared_ptr<const VoxelGrid> occ, infl, surf;
  std::shared_ptr<const FreeComponents> comps;
  std::shared_ptr<const JpsGrid> jgrid, coarse;
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    refresh(*cache_, map, config_.inflation_radius, config_.jps_coarse_factor);
    occ = cache_->occupied;
    infl = cache_->inflated;
    surf = cache_->surface;
    comps = cache_->components;
    jgrid = cache_->jps;
    coarse = cache_->coarse;
  }

  const Eigen::Vector3i gmax = occ->size - Eigen::Vector3i::Ones();
  auto inGrid = [&](const Eigen::Vector3d& p) { return map.inBounds(p) && occ->inside(occ->cellAt(p)); };
  if (!inGrid(req.start))
    return fail(CorridorStatus::kStartOutOfBounds, "start " + fmt(req.start) + " is outside the map bounds " +
                                                       fmt(occ->centre(Eigen::Vector3i::Zero())) + " .. " + fmt(occ->centre(gmax)));
  if (!inGrid(req.goal))
    return fail(CorridorStatus::kGoalOutOfBounds, "goal " + fmt(req.goal) + " is outside the map bounds " +
                                                      fmt(occ->centre(Eigen::Vector3i::Zero())) + " .. " + fmt(occ->centre(gmax)));
  if (occ->blockedAt(req.start))
    return fail(CorridorStatus::kStartOccupied, "start " + fmt(req.start) + " is inside an occupied voxel");
  if (occ->blockedAt(req.goal))
    return fail(CorridorStatus::kGoalOccupied, "goal " + fmt(req.goal) + " is inside an occupied voxel");

  // Leave the inflation margin first when start or goal lie inside it.
  const double escape_dist = config_.inflation_radius + 2.0 * occ->resolution;
  Eigen::Vector3d s = req.start, t = req.goal;
  const bool s_escape = infl->blockedAt(s), t_escape = infl->blockedAt(t);
  if (s_escape && !escapePoint(*occ, *infl, req.start, escape_dist, &s))
    return fail(CorridorStatus::kStartOccupied, "start " + fmt(req.start) + " is closer than the inflation radius " +
                                                    std::to_string(config_.inflation_radius) +
                                                    " m to obstacles and no free point is in straight reach");
  if (t_escape && !escapePoint(*occ, *infl, req.goal, escape_dist, &t))
    return fail(CorridorStatus::kGoalOccupied, "goal " + fmt(req.goal) + " is closer than the inflation radius " +
                                                   std::to_string(config_.inflation_radius) +
                                                   " m to obstacles and no free point is in straight reach");

  // Different free components of the inflated grid: no search can connect them (every
  // method searches that grid), so say so at once instead of exhausting the start's region.
  const int comp_s = comps->label(infl->cellAt(s)), comp_t = comps->label(infl->cellAt(t));
  if (comp_s < 0 || comp_t < 0 || comp_s != comp_t) {
    auto cells = [&](int c) { return c < 0 ? std::string("no") : std::to_string(comps->sizes()[size_t(c)]); };
    res.search_time_ms = msSince(t0);
    return fail(CorridorStatus::kUnreachable,
                "no collision-free path from " + fmt(req.start) + " to " + fmt(req.goal) + " keeping " +
                    std::to_string(config_.inflation_radius) + " m from obstacles: they lie in different free regions (" +
                    cells(comp_s) + " and " + cells(comp_t) + " cells) of the map inflated by that much");
  }

  std::vector<Eigen::Vector3d> mid;  // search path from s to t
  if (config_.method == SearchMethod::kJps) {
    const GridSearchResult r =
        coarse ? jpsSearchGuided(*jgrid, *coarse, config_.jps_coarse_factor, infl->cellAt(s), infl->cellAt(t),
                                 config_.jps_time_limit_s)
               : jpsSearch(*jgrid, infl->cellAt(s), infl->cellAt(t), config_.jps_time_limit_s);
    if (r.timed_out) {
      res.search_time_ms = msSince(t0);
      return fail(CorridorStatus::kTimeout, "JPS found no path from " + fmt(req.start) + " to " + fmt(req.goal) +
                                                " within " + std::to_string(config_.jps_time_limit_s) + " s (" +
                                                std::to_string(r.expansions) + " jump points)");
    }
    if (!r.found) {
      res.search_time_ms = msSince(t0);
      return fail(CorridorStatus::kUnreachable, "no collision-free path from " + fmt(req.start) + " to " +
                                                    fmt(req.goal) + " keeping " +
                                                    std::to_string(config_.inflation_radius) + " m from obstacles");
    }
    for (const auto& c : r.cells) mid.push_back(infl->centre(c));
    mid.front() = s;  // the exact points instead of their cell centres
    mid.back() = t;
  } else if (!omplSearch(*infl, s, t, config_.method, config_.ompl_time_limit_s, &mid)) {
    res.search_time_ms = msSince(t0);
    return fail(CorridorStatus::kTimeout, std::string(toString(config_.method)) + " found no path from " +
                                              fmt(req.start) + " to " + fmt(req.goal) + " within " +
                                              std::to_string(config_.ompl_time_limit_s) + " s");
  }
  mid = shortcut(*infl, dropCollinear(mid));
  std::vector<Eigen::Vector3d> path;
  if (s_escape) path.push_back(req.start);
  path.insert(path.end(), mid.begin(), mid.end());
  if (t_escape) path.push_back(req.goal);
  if (path.size() == 1) path.push_back(path.back());
  res.path = path;
  res.search_time_ms = msSince(t0);

  // Decomposition.
  const auto t1 = Clock::now();
  std::vector<Eigen::Vector3d> entry;  // per polyhedron: the path point it shares with the previous one
  const size_t nseg = path.size() - 1;
  // A polyhedron per path segment not already held by the previous one. With path shapes,
  // each is first grown to also hold the first of req.path_shapes that fits placed at both
  // ends of its segment (else none), and a segment counts as held only when the previous
  // polyhedron holds its shape at the segment's end too.
  std::vector<int> holds;  // per polyhedron: the path_shapes index it was grown with, or -1
  auto shapeAt = [&](int shape, const Eigen::Vector3d& x, std::vector<Eigen::Vector3d>* out) {
    for (const auto& o : req.path_shapes[size_t(shape)]) out->push_back(x + o);
  };
  // Grows one polyhedron and appends it; `shared` is the point it shares with the previous one.
  auto grow = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                  const Eigen::Vector3d& shared, int shape) -> std::string {
    Polyhedron poly;
    const std::string why = growPolyhedron(*surf, map.boundsMin(), map.boundsMax(), a, b, keep,
                                           config_.local_box_half_size, config_.shrink_distance + 1e-4, &poly);
    if (!why.empty()) return why;
    if (config_.shrink_distance > 0.0) poly.b.array() -= config_.shrink_distance;
    res.polyhedra.push_back(std::move(poly));
    entry.push_back(shared);
    holds.push_back(shape);
    if (shape >= 0) ++res.polyhedra_holding_shape;
    return "";
  };
  for (size_t i = 0; i < nseg; ++i) {
    const bool last = i + 1 == nseg;
    if (!res.polyhedra.empty()) {
      // Redundant when the previous polyhedron already holds this segment (and, for the
      // last one, the goal keep points): convexity makes the end point enough.
      const Polyhedron& prev = res.polyhedra.back();
      std::vector<Eigen::Vector3d> need = {path[i + 1]};
      if (holds.back() >= 0) shapeAt(holds.back(), path[i + 1], &need);
      if (last) need.insert(need.end(), req.goal_keep_points.begin(), req.goal_keep_points.end());
      bool covers = true;
      for (size_t k = 0; k < need.size(); ++k) covers = covers && prev.contains(need[k], k == 0 ? 1e-3 : 1e-4);
      if (covers) continue;
    }
    // Keep points ride on the segment's polyhedron when they fit; otherwise (the hull of
    // segment and keep points grazes an obstacle) they get a polyhedron of their own
    // grown around the path end point, which overlaps the segment's one around that point.
    const std::vector<Eigen::Vector3d> none;
    const auto& skeep = i == 0 ? req.start_keep_points : none;
    const auto& gkeep = last ? req.goal_keep_points : none;
    std::vector<Eigen::Vector3d> both = skeep;
    both.insert(both.end(), gkeep.begin(), gkeep.end());
    bool grown = false;
    for (int k = 0; k < static_cast<int>(req.path_shapes.size()) && !grown; ++k) {
      std::vector<Eigen::Vector3d> with_shape = both;
      shapeAt(k, path[i], &with_shape);
      shapeAt(k, path[i + 1], &with_shape);
      grown = grow(path[i], path[i + 1], with_shape, path[i], k).empty();
    }
    if (grown) continue;
    std::string why = grow(path[i], path[i + 1], both, path[i], -1);
    if (!why.empty() && !both.empty()) {
      why.clear();
      if (!skeep.empty()) why = grow(path[i], path[i], skeep, path[i], -1);
      if (why.empty()) why = grow(path[i], path[i + 1], gkeep, path[i], -1);
      if (!why.empty() && !gkeep.empty()) {
        why = grow(path[i], path[i + 1], none, path[i], -1);
        if (why.empty()) why = grow(path[i + 1], path[i + 1], gkeep, path[i + 1], -1);
      }
    }
    if (!why.empty()) {
      res.decomposition_time_ms = msSince(t1);
      return fail(CorridorStatus::kDecompositionFailed, why);
    }
  }
  // Certify what the planner relies on.
  for (const auto& k : req.start_keep_points)
    if (!res.polyhedra.front().contains(k))
      return fail(CorridorStatus::kDecompositionFailed,
                  "start keep point " + fmt(k) + " does not fit in the first polyhedron (shrink " +
                      std::to_string(config_.shrink_distance) + " m)");
  for (const auto& k : req.goal_keep_points)
    if (!res.polyhedra.back().contains(k))
      return fail(CorridorStatus::kDecompositionFailed,
                  "goal keep point " + fmt(k) + " does not fit in the last polyhedron (shrink " +
                      std::to_string(config_.shrink_distance) + " m)");
  for (size_t k = 1; k < res.polyhedra.size(); ++k)
    if (!res.polyhedra[k - 1].contains(entry[k], 1e-4) || !res.polyhedra[k].contains(entry[k], 1e-4))
      return fail(CorridorStatus::kDecompositionFailed,
                  "polyhedra " + std::to_string(k - 1) + " and " + std::to_string(k) +
                      " do not overlap with an interior around path point " + fmt(entry[k]));
  res.junctions.assign(entry.begin() + 1, entry.end());
  res.decomposition_time_ms = msSince(t1);
  res.status = CorridorStatus::kSuccess;
  res.reason = "corridor of " + std::to_string(res.polyhedra.size()) + " polyhedra along " +
               std::to_string(path.size()) + " path points";
  if (!req.path_shapes.empty())
    res.reason += " (" + std::to_string(res.polyhedra_holding_shape) + " hold a robot shape along their segment)";
  return res;
}

}  // namespace am_mapping
