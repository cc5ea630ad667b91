// Path search + convex decomposition. build() runs its steps in order: the end-point checks,
// the escape out of the inflation margin, the free-region check, the path search (JPS or OMPL)
// and its pruning, then the decomposition, one polyhedron per path segment not already held
// (grown in corridor_grow.cpp), and the certification of what the planner relies on.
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
#include <limits>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "am_mapping/jps.h"
#include "am_mapping/voxel_grid.h"
#include "corridor_internal.h"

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
  /// The map's boxes when its geometry is exact (OccupancyMap::exactGeometry): the search is
  /// inflated from them and the polyhedra are cut against them; null otherwise (voxels).
  std::shared_ptr<const std::vector<BoxObstacle>> boxes;
};

namespace {
constexpr int64_t kGuidedMinCells = 1000000;  // smaller grids: the exact search is fast anyway

/// m; how far inside a grown polyhedron (before its shrink) every seed must stay.
double keepMargin(const CorridorConfig& config) { return config.shrink_distance + 1e-4; }

/// One polyhedron around a-b holding `keep`: cut against the exact boxes when given, else
/// against the surface voxels; empty reason on success.
std::string growOne(const CorridorConfig& cfg, const OccupancyMap& map, const VoxelGrid& surface,
                    const std::vector<BoxObstacle>* boxes, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const std::vector<Eigen::Vector3d>& keep, Polyhedron* poly) {
  if (boxes)
    return detail::growPolyhedronAgainstBoxes(*boxes, map.boundsMin(), map.boundsMax(), a, b, keep,
                                              cfg.local_box_half_size, keepMargin(cfg), poly);
  return detail::growPolyhedron(surface, map.boundsMin(), map.boundsMax(), a, b, keep, cfg.local_box_half_size,
                                keepMargin(cfg), poly);
}
}  // namespace

CorridorBuilder::CorridorBuilder(const CorridorConfig& config) : config_(config), cache_(std::make_shared<Cache>()) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("CorridorConfig: " + why);
}

std::string detail::fmt(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

namespace {

using detail::fmt;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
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

// The derived grids of one map revision that one build() works on (held: a build on a newer
// revision meanwhile replaces the cached ones).
struct Grids {
  std::shared_ptr<const VoxelGrid> occ, infl, surf;
  std::shared_ptr<const std::vector<BoxObstacle>> boxes;  ///< exact geometry, or null
  std::shared_ptr<const FreeComponents> comps;
  std::shared_ptr<const JpsGrid> jgrid, coarse;
};

// Where the search starts and ends: the start and the goal, or the points they escape to.
struct SearchEnds {
  Eigen::Vector3d s, t;
  bool s_escape{false}, t_escape{false};  ///< s (t) is the start's (goal's) escape point
};

// Fails the build with `status` and `why`: no corridor. False, for the steps' `return fail(...)`.
bool fail(CorridorResult* res, CorridorStatus status, const std::string& why) {
  res->status = status;
  res->reason = why;
  res->polyhedra.clear();
  res->junctions.clear();
  return false;
}

// Start and goal inside the map's grid and not in an occupied voxel.
bool checkEndpoints(const OccupancyMap& map, const VoxelGrid& occ, const CorridorRequest& req, CorridorResult* res) {
  const Eigen::Vector3i gmax = occ.size - Eigen::Vector3i::Ones();
  auto inGrid = [&](const Eigen::Vector3d& p) { return map.inBounds(p) && occ.inside(occ.cellAt(p)); };
  if (!inGrid(req.start))
    return fail(res, CorridorStatus::kStartOutOfBounds,
                "start " + fmt(req.start) + " is outside the map bounds " + fmt(occ.centre(Eigen::Vector3i::Zero())) +
                    " .. " + fmt(occ.centre(gmax)));
  if (!inGrid(req.goal))
    return fail(res, CorridorStatus::kGoalOutOfBounds,
                "goal " + fmt(req.goal) + " is outside the map bounds " + fmt(occ.centre(Eigen::Vector3i::Zero())) +
                    " .. " + fmt(occ.centre(gmax)));
  if (occ.blockedAt(req.start))
    return fail(res, CorridorStatus::kStartOccupied, "start " + fmt(req.start) + " is inside an occupied voxel");
  if (occ.blockedAt(req.goal))
    return fail(res, CorridorStatus::kGoalOccupied, "goal " + fmt(req.goal) + " is inside an occupied voxel");
  return true;
}

// Leave the inflation margin first when start or goal lie inside it.
bool escapeInflationMargin(const Grids& g, double inflation_radius, const CorridorRequest& req, SearchEnds* ends,
                           CorridorResult* res) {
  const double escape_dist = inflation_radius + 2.0 * g.occ->resolution;
  ends->s = req.start;
  ends->t = req.goal;
  ends->s_escape = g.infl->blockedAt(ends->s);
  ends->t_escape = g.infl->blockedAt(ends->t);
  if (ends->s_escape && !escapePoint(*g.occ, *g.infl, req.start, escape_dist, &ends->s))
    return fail(res, CorridorStatus::kStartOccupied,
                "start " + fmt(req.start) + " is closer than the inflation radius " + std::to_string(inflation_radius) +
                    " m to obstacles and no free point is in straight reach");
  if (ends->t_escape && !escapePoint(*g.occ, *g.infl, req.goal, escape_dist, &ends->t))
    return fail(res, CorridorStatus::kGoalOccupied,
                "goal " + fmt(req.goal) + " is closer than the inflation radius " + std::to_string(inflation_radius) +
                    " m to obstacles and no free point is in straight reach");
  return true;
}

// Different free components of the inflated grid: no search can connect them (every
// method searches that grid), so say so at once instead of exhausting the start's region.
bool checkOneFreeRegion(const Grids& g, double inflation_radius, const CorridorRequest& req, const SearchEnds& ends,
                        CorridorResult* res) {
  const int comp_s = g.comps->label(g.infl->cellAt(ends.s)), comp_t = g.comps->label(g.infl->cellAt(ends.t));
  if (comp_s < 0 || comp_t < 0 || comp_s != comp_t) {
    auto cells = [&](int c) { return c < 0 ? std::string("no") : std::to_string(g.comps->sizes()[size_t(c)]); };
    return fail(res, CorridorStatus::kUnreachable,
                "no collision-free path from " + fmt(req.start) + " to " + fmt(req.goal) + " keeping " +
                    std::to_string(inflation_radius) + " m from obstacles: they lie in different free regions (" +
                    cells(comp_s) + " and " + cells(comp_t) + " cells) of the map inflated by that much");
  }
  return true;
}

// JPS on the inflated grid, guided by the coarse grid when there is one.
bool jpsPath(const Grids& g, const CorridorConfig& cfg, const CorridorRequest& req, const SearchEnds& ends,
             std::vector<Eigen::Vector3d>* mid, CorridorResult* res) {
  const GridSearchResult r =
      g.coarse ? jpsSearchGuided(*g.jgrid, *g.coarse, cfg.jps_coarse_factor, g.infl->cellAt(ends.s),
                                 g.infl->cellAt(ends.t), cfg.jps_time_limit_s)
               : jpsSearch(*g.jgrid, g.infl->cellAt(ends.s), g.infl->cellAt(ends.t), cfg.jps_time_limit_s);
  if (r.timed_out)
    return fail(res, CorridorStatus::kTimeout, "JPS found no path from " + fmt(req.start) + " to " + fmt(req.goal) +
                                                   " within " + std::to_string(cfg.jps_time_limit_s) + " s (" +
                                                   std::to_string(r.expansions) + " jump points)");
  if (!r.found)
    return fail(res, CorridorStatus::kUnreachable, "no collision-free path from " + fmt(req.start) + " to " +
                                                       fmt(req.goal) + " keeping " +
                                                       std::to_string(cfg.inflation_radius) + " m from obstacles");
  for (const auto& c : r.cells) mid->push_back(g.infl->centre(c));
  mid->front() = ends.s;  // the exact points instead of their cell centres
  mid->back() = ends.t;
  return true;
}

// The search path from s to t on the inflated grid, by the configured method.
bool searchPath(const Grids& g, const CorridorConfig& cfg, const CorridorRequest& req, const SearchEnds& ends,
                std::vector<Eigen::Vector3d>* mid, CorridorResult* res) {
  if (cfg.method == SearchMethod::kJps) return jpsPath(g, cfg, req, ends, mid, res);
  if (!omplSearch(*g.infl, ends.s, ends.t, cfg.method, cfg.ompl_time_limit_s, mid))
    return fail(res, CorridorStatus::kTimeout, std::string(toString(cfg.method)) + " found no path from " +
                                                   fmt(req.start) + " to " + fmt(req.goal) + " within " +
                                                   std::to_string(cfg.ompl_time_limit_s) + " s");
  return true;
}

// The corridor's path: the pruned search path, from the start and to the goal themselves where
// it begins or ends at their escape points.
std::vector<Eigen::Vector3d> corridorPath(const VoxelGrid& infl, const std::vector<Eigen::Vector3d>& search_path,
                                          const CorridorRequest& req, const SearchEnds& ends) {
  const std::vector<Eigen::Vector3d> mid = shortcut(infl, dropCollinear(search_path));
  std::vector<Eigen::Vector3d> path;
  if (ends.s_escape) path.push_back(req.start);
  path.insert(path.end(), mid.begin(), mid.end());
  if (ends.t_escape) path.push_back(req.goal);
  if (path.size() == 1) path.push_back(path.back());  // start and goal in one cell: a segment all the same
  return path;
}

// A polyhedron per path segment not already held by the previous one. With path shapes,
// each is first grown to also hold the first of req.path_shapes that fits placed at both
// ends of its segment (else none), and a segment counts as held only when the previous
// polyhedron holds its shape at the segment's end too.
class Decomposition {
 public:
  /// `boxes`: the exact geometry the polyhedra are cut against, or null (the surface voxels).
  Decomposition(const CorridorConfig& cfg, const OccupancyMap& map, const VoxelGrid& surface,
                const std::vector<BoxObstacle>* boxes, const CorridorRequest& req, CorridorResult* res)
      : cfg_(cfg), map_(map), surface_(surface), boxes_(boxes), req_(req), res_(res) {}
  /// Grows the polyhedra along `path` into res->polyhedra; empty on success, else why a
  /// segment got none.
  std::string alongPath(const std::vector<Eigen::Vector3d>& path);
  /// Certifies what the planner relies on: empty when it holds, else why not.
  std::string certify() const;
  const std::vector<Eigen::Vector3d>& entry() const { return entry_; }

 private:
  void shapeAt(int shape, const Eigen::Vector3d& x, std::vector<Eigen::Vector3d>* out) const;
  std::string grow(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                   const Eigen::Vector3d& shared, int shape);
  bool previousHolds(const Eigen::Vector3d& end, bool last) const;
  std::string growSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool first, bool last);
  bool growHoldingAShape(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep);
  std::string growKeepPointsApart(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const std::vector<Eigen::Vector3d>& skeep, const std::vector<Eigen::Vector3d>& gkeep);

  const CorridorConfig& cfg_;
  const OccupancyMap& map_;
  const VoxelGrid& surface_;
  const std::vector<BoxObstacle>* boxes_;
  const CorridorRequest& req_;
  CorridorResult* res_;
  std::vector<Eigen::Vector3d> entry_;  ///< per polyhedron: the path point it shares with the previous one
  std::vector<int> holds_;              ///< per polyhedron: the path_shapes index it was grown with, or -1
};

// Appends path shape `shape` placed at x.
void Decomposition::shapeAt(int shape, const Eigen::Vector3d& x, std::vector<Eigen::Vector3d>* out) const {
  for (const auto& o : req_.path_shapes[size_t(shape)]) out->push_back(x + o);
}

// Grows one polyhedron and appends it; `shared` is the point it shares with the previous one.
std::string Decomposition::grow(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const std::vector<Eigen::Vector3d>& keep, const Eigen::Vector3d& shared, int shape) {
  Polyhedron poly;
  const std::string why = growOne(cfg_, map_, surface_, boxes_, a, b, keep, &poly);
  if (!why.empty()) return why;
  if (cfg_.shrink_distance > 0.0) poly.b.array() -= cfg_.shrink_distance;
  res_->polyhedra.push_back(std::move(poly));
  entry_.push_back(shared);
  holds_.push_back(shape);
  if (shape >= 0) ++res_->polyhedra_holding_shape;
  return "";
}

std::string Decomposition::alongPath(const std::vector<Eigen::Vector3d>& path) {
  const size_t nseg = path.size() - 1;
  for (size_t i = 0; i < nseg; ++i) {
    const bool last = i + 1 == nseg;
    if (!res_->polyhedra.empty() && previousHolds(path[i + 1], last)) continue;
    const std::string why = growSegment(path[i], path[i + 1], i == 0, last);
    if (!why.empty()) return why;
  }
  return "";
}

// Redundant when the previous polyhedron already holds this segment (and, for the
// last one, the goal keep points): convexity makes the end point enough.
bool Decomposition::previousHolds(const Eigen::Vector3d& end, bool last) const {
  const Polyhedron& prev = res_->polyhedra.back();
  std::vector<Eigen::Vector3d> need = {end};
  if (holds_.back() >= 0) shapeAt(holds_.back(), end, &need);
  if (last) need.insert(need.end(), req_.goal_keep_points.begin(), req_.goal_keep_points.end());
  bool covers = true;
  for (size_t k = 0; k < need.size(); ++k) covers = covers && prev.contains(need[k], k == 0 ? 1e-3 : 1e-4);
  return covers;
}

// Keep points ride on the segment's polyhedron when they fit; otherwise (the hull of
// segment and keep points grazes an obstacle) they get a polyhedron of their own
// grown around the path end point, which overlaps the segment's one around that point.
std::string Decomposition::growSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool first, bool last) {
  const std::vector<Eigen::Vector3d> none;
  const auto& skeep = first ? req_.start_keep_points : none;
  const auto& gkeep = last ? req_.goal_keep_points : none;
  std::vector<Eigen::Vector3d> both = skeep;
  both.insert(both.end(), gkeep.begin(), gkeep.end());
  if (growHoldingAShape(a, b, both)) return "";
  const std::string why = grow(a, b, both, a, -1);
  if (why.empty() || both.empty()) return why;
  return growKeepPointsApart(a, b, skeep, gkeep);
}

// With path shapes: grown holding the first that fits placed at both ends of a-b; false when
// none fits (or there are none).
bool Decomposition::growHoldingAShape(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const std::vector<Eigen::Vector3d>& keep) {
  for (int k = 0; k < static_cast<int>(req_.path_shapes.size()); ++k) {
    std::vector<Eigen::Vector3d> with_shape = keep;
    shapeAt(k, a, &with_shape);
    shapeAt(k, b, &with_shape);
    if (grow(a, b, with_shape, a, k).empty()) return true;
  }
  return false;
}

// The start keep points around the start point a, then the goal keep points with the segment;
// failing that, the segment alone and the goal keep points around the goal point b.
std::string Decomposition::growKeepPointsApart(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                               const std::vector<Eigen::Vector3d>& skeep,
                                               const std::vector<Eigen::Vector3d>& gkeep) {
  std::string why;
  if (!skeep.empty()) why = grow(a, a, skeep, a, -1);
  if (why.empty()) why = grow(a, b, gkeep, a, -1);
  if (!why.empty() && !gkeep.empty()) {
    why = grow(a, b, {}, a, -1);
    if (why.empty()) why = grow(b, b, gkeep, b, -1);
  }
  return why;
}

std::string Decomposition::certify() const {
  const Corridor& polys = res_->polyhedra;
  for (const auto& k : req_.start_keep_points)
    if (!polys.front().contains(k))
      return "start keep point " + fmt(k) + " does not fit in the first polyhedron (shrink " +
             std::to_string(cfg_.shrink_distance) + " m)";
  for (const auto& k : req_.goal_keep_points)
    if (!polys.back().contains(k))
      return "goal keep point " + fmt(k) + " does not fit in the last polyhedron (shrink " +
             std::to_string(cfg_.shrink_distance) + " m)";
  for (size_t k = 1; k < polys.size(); ++k)
    if (!polys[k - 1].contains(entry_[k], 1e-4) || !polys[k].contains(entry_[k], 1e-4))
      return "polyhedra " + std::to_string(k - 1) + " and " + std::to_string(k) +
             " do not overlap with an interior around path point " + fmt(entry_[k]);
  return "";
}

// Decomposes res->path into the corridor and certifies it: kSuccess, or kDecompositionFailed
// with the reason.
void decompose(const CorridorConfig& cfg, const OccupancyMap& map, const VoxelGrid& surface,
               const std::vector<BoxObstacle>* boxes, const CorridorRequest& req, CorridorResult* res) {
  const auto t1 = Clock::now();
  Decomposition decomposition(cfg, map, surface, boxes, req, res);
  std::string why = decomposition.alongPath(res->path);
  if (!why.empty()) {
    res->decomposition_time_ms = msSince(t1);
    fail(res, CorridorStatus::kDecompositionFailed, why);
    return;
  }
  why = decomposition.certify();
  if (!why.empty()) {
    fail(res, CorridorStatus::kDecompositionFailed, why);
    return;
  }
  res->junctions.assign(decomposition.entry().begin() + 1, decomposition.entry().end());
  res->decomposition_time_ms = msSince(t1);
  res->status = CorridorStatus::kSuccess;
  res->reason = "corridor of " + std::to_string(res->polyhedra.size()) + " polyhedra along " +
                std::to_string(res->path.size()) + " path points";
  if (!req.path_shapes.empty())
    res->reason += " (" + std::to_string(res->polyhedra_holding_shape) + " hold a robot shape along their segment)";
}

}  // namespace

void CorridorBuilder::refresh(Cache& cache, const OccupancyMap& map, const CorridorConfig& config) {
  if (cache.occupied && cache.revision == map.revision()) return;
  cache.occupied = map.occupancyGrid();
  cache.boxes = map.exactGeometry() ? std::make_shared<const std::vector<BoxObstacle>>(map.boxes()) : nullptr;
  cache.inflated = std::make_shared<VoxelGrid>(cache.boxes
                                                   ? detail::inflateBoxes(*cache.occupied, *cache.boxes, config.inflation_radius)
                                                   : inflate(*cache.occupied, config.inflation_radius));
  cache.surface = std::make_shared<VoxelGrid>(surfaceCells(*cache.occupied));
  cache.components = std::make_shared<FreeComponents>(*cache.inflated);
  cache.jps = std::make_shared<JpsGrid>(*cache.inflated, config.jps_jump_tables ? JpsGrid::kStraightTableMinCells
                                                                                : std::numeric_limits<int64_t>::max());
  cache.coarse.reset();
  if (config.jps_coarse_factor > 1 && cache.inflated->numCells() > kGuidedMinCells)
    cache.coarse = std::make_shared<JpsGrid>(coarsenFree(*cache.inflated, config.jps_coarse_factor));
  cache.revision = map.revision();
}

void CorridorBuilder::prepare(const OccupancyMap& map) const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  refresh(*cache_, map, config_);
}

std::string CorridorBuilder::holdsAround(const OccupancyMap& map, const Eigen::Vector3d& point,
                                         const std::vector<Eigen::Vector3d>& keep) const {
  std::shared_ptr<const VoxelGrid> surface;
  std::shared_ptr<const std::vector<BoxObstacle>> boxes;
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    refresh(*cache_, map, config_);
    surface = cache_->surface;
    boxes = cache_->boxes;
  }
  Polyhedron poly;
  return growOne(config_, map, *surface, boxes.get(), point, point, keep, &poly);
}

CorridorResult CorridorBuilder::build(const OccupancyMap& map, const CorridorRequest& req) const {
  CorridorResult res;
  const auto t0 = Clock::now();

  // Derived grids, once per map revision.
  Grids g;
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    refresh(*cache_, map, config_);
    g.occ = cache_->occupied;
    g.infl = cache_->inflated;
    g.surf = cache_->surface;
    g.comps = cache_->components;
    g.jgrid = cache_->jps;
    g.coarse = cache_->coarse;
    g.boxes = cache_->boxes;
  }

  SearchEnds ends;
  if (!checkEndpoints(map, *g.occ, req, &res) || !escapeInflationMargin(g, config_.inflation_radius, req, &ends, &res))
    return res;
  // The search time covers the free-region check, the search and the pruning, found or not.
  std::vector<Eigen::Vector3d> mid;  // search path from s to t
  const bool found =
      checkOneFreeRegion(g, config_.inflation_radius, req, ends, &res) && searchPath(g, config_, req, ends, &mid, &res);
  if (found) res.path = corridorPath(*g.infl, mid, req, ends);
  res.search_time_ms = msSince(t0);
  if (!found) return res;

  decompose(config_, map, *g.surf, g.boxes.get(), req, &res);
  return res;
}

}  // namespace am_mapping
