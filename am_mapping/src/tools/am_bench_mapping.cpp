// Benchmark of the am_mapping core (Release build): prints median timings.
//   am_bench_mapping [--repeat N] [--config-dir DIR] [--geb079 PATH] [--routes N]
// --config-dir: S1 / S2 maps from DIR/scenarios/s1.yaml and s2a.yaml (else built in, same
// boxes); --geb079: the map file (default: the repository's am_mapping/test/data/geb079.bt);
// --geb079 '' skips the geb079 figures; --routes: the number of geb079 routes (default 24).
// Figures: corridor time for the S1 and S2 maps (REFERENCE.md section 3), load + corridor
// on geb079.bt between its two far ends, corridors on geb079 routes between random free points
// (exact and guided JPS), insertion of a 20,000-point cloud at 5 m range.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/occupancy_map.h"

using namespace am_mapping;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string fmtv(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

// Far ends of a map: inside the largest free component of the inflated grid, at the middle
// third of the height (inside the building, not above or below it), the cells with the
// smallest and the largest x.
bool farFreePoints(const VoxelGrid& infl, Eigen::Vector3d* s, Eigen::Vector3d* g) {
  std::vector<int> labels;
  const auto sizes = labelFreeComponents(infl, &labels);
  if (sizes.empty()) return false;
  const int big = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  int64_t lo = -1, hi = -1;
  for (int64_t i = 0; i < infl.numCells(); ++i) {
    if (labels[size_t(i)] != big) continue;
    const Eigen::Vector3i c = infl.cellOf(i);
    if (c.z() < infl.size.z() / 3 || c.z() > 2 * infl.size.z() / 3) continue;
    if (lo < 0 || c.x() < infl.cellOf(lo).x()) lo = i;
    if (hi < 0 || c.x() > infl.cellOf(hi).x()) hi = i;
  }
  if (lo < 0) return false;
  *s = infl.centre(infl.cellOf(lo));
  *g = infl.centre(infl.cellOf(hi));
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

MapSpec s1Spec() {
  MapSpec s;
  s.boxes.push_back({{0.0, -1.2, -0.6}, {0.6, 1.2, 1.2}, 0.0});
  return s;
}

MapSpec s2Spec() {
  MapSpec s;
  s.boxes.push_back({{1.0, 1.0, -0.6}, {2.2, 1.6, 1.2}, 0.3});
  s.boxes.push_back({{0.4, -1.6, -0.6}, {1.6, -1.0, 1.2}, 0.0});
  s.boxes.push_back({{-2.2, -0.8, -0.6}, {-1.6, 0.4, 1.2}, 0.0});
  s.boxes.push_back({{-0.3, -0.3, -0.6}, {0.3, 0.3, 0.6}, 0.0});
  return s;
}

// The robot hull (rotor tips, shoulder, elbow, end-effector at theta = [0.6, -0.9]) at a
// body position, level, yaw 0: what the planner passes as keep points.
std::vector<Eigen::Vector3d> hullAt(const Eigen::Vector3d& x) {
  return {x + Eigen::Vector3d(0.345, 0, 0), x + Eigen::Vector3d(-0.345, 0, 0), x + Eigen::Vector3d(0, 0.345, 0),
          x + Eigen::Vector3d(0, -0.345, 0), x + Eigen::Vector3d(0, 0, -0.09), x + Eigen::Vector3d(0.19, 0, -0.22),
          x + Eigen::Vector3d(0.4478, 0, -0.1401)};
}

void corridorCase(const char* name, const MapSpec& spec, const Eigen::Vector3d& s, const Eigen::Vector3d& g,
                  int repeat) {
  const auto map = OccupancyMap::fromSpec(spec);
  CorridorRequest req;
  req.start = s;
  req.goal = g;
  req.start_keep_points = hullAt(s);
  req.goal_keep_points = hullAt(g);
  std::vector<double> cold, warm;
  CorridorResult r;
  for (int i = 0; i < repeat; ++i) {
    const CorridorBuilder builder{CorridorConfig{}};  // fresh cache: inflation included
    auto t0 = Clock::now();
    r = builder.build(*map, req);
    auto t1 = Clock::now();
    r = builder.build(*map, req);  // same map revision: cached inflated grid
    auto t2 = Clock::now();
    cold.push_back(ms(t0, t1));
    warm.push_back(ms(t1, t2));
  }
  std::printf("%-8s corridor: status=%s polyhedra=%zu path_points=%zu  median cold %.2f ms, cached %.2f ms"
              " (search %.2f, decomposition %.2f)  [target <= 5 ms]\n",
              name, toString(r.status), r.polyhedra.size(), r.path.size(), median(cold), median(warm),
              r.search_time_ms, r.decomposition_time_ms);
  if (!r.ok()) std::printf("         reason: %s\n", r.reason.c_str());
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

/// One row of the geb079 route figures: every route's corridor with one search configuration.
void routeRow(const OccupancyMap& map, const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pairs,
              double clearance, int factor, bool tables) {
  CorridorConfig cfg;
  cfg.inflation_radius = clearance;
  cfg.jps_coarse_factor = factor;
  cfg.jps_jump_tables = tables;
  const CorridorBuilder builder{cfg};
  auto t0 = Clock::now();
  builder.prepare(map);
  const double prep = ms(t0, Clock::now());
  std::vector<double> ok_ms, fail_ms;
  double length = 0.0;
  int ok = 0, unreachable = 0, timeout = 0, other = 0;
  for (const auto& [a, b] : pairs) {
    CorridorRequest req;
    req.start = a;
    req.goal = b;
    req.start_keep_points = hullAt(a);
    req.goal_keep_points = hullAt(b);
    const auto t1 = Clock::now();
    const CorridorResult r = builder.build(map, req);
    const double t = ms(t1, Clock::now());
    if (r.ok()) {
      ++ok;
      ok_ms.push_back(t);
      for (size_t k = 1; k < r.path.size(); ++k) length += (r.path[k] - r.path[k - 1]).norm();
    } else {
      (r.status == CorridorStatus::kUnreachable ? unreachable : r.status == CorridorStatus::kTimeout ? timeout : other) += 1;
      fail_ms.push_back(t);
    }
  }
  std::printf("geb079 routes clearance %.2f m, %s%s: prepare %.1f ms; %d corridors: median %.1f ms, p95 %.1f ms,"
              " path %.2f m in all; failures: %d unreachable, %d timeouts, %d other (median %.1f ms, max %.1f ms)"
              "  [target p95 <= 100 ms]\n",
              clearance, factor > 1 ? "guided JPS (coarse factor 4)" : "exact JPS", tables ? " + jump tables" : "", prep,
              ok, quantile(ok_ms, 0.5), quantile(ok_ms, 0.95), length, unreachable, timeout, other, quantile(fail_ms, 0.5),
              quantile(fail_ms, 1.0));
}

void routeCases(const std::string& geb, int routes) {
  const auto map = OccupancyMap::loadBt(geb);
  const Eigen::Vector3d anchor(-5.6, 0.0, 1.1);
  const VoxelGrid pick = inflate(*map->occupancyGrid(), 0.4);
  std::vector<int> labels;
  labelFreeComponents(pick, &labels);
  if (pick.blockedAt(anchor)) {
    std::printf("geb079 routes: the hallway anchor %s is not free\n", fmtv(anchor).c_str());
    return;
  }
  const int comp = labels[size_t(pick.index(pick.cellAt(anchor)))];
  std::vector<Eigen::Vector3d> cells;
  for (int64_t i = 0; i < pick.numCells(); ++i) {
    if (labels[size_t(i)] != comp) continue;
    const Eigen::Vector3d p = pick.centre(pick.cellOf(i));
    if (std::abs(p.z() - anchor.z()) <= 0.4) cells.push_back(p);
  }
  // A route end must hold the robot: every hull point 5 cm inside the map bounds and 10 cm
  // from any occupied voxel (the search clearance is the multirotor's, not the arm's), else the
  // corridor fails at the end, after the whole search, for a reason that is not the route's.
  const auto holds = [&](const Eigen::Vector3d& p) {
    for (const auto& k : hullAt(p))
      if ((k - map->boundsMin()).minCoeff() < 0.05 || (map->boundsMax() - k).minCoeff() < 0.05 ||
          map->distanceLowerBound(k) < 0.1)
        return false;
    return true;
  };
  std::mt19937 rng(12);
  std::uniform_int_distribution<size_t> any(0, cells.size() - 1);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
  while (int(pairs.size()) < routes) {
    const Eigen::Vector3d a = cells[any(rng)], b = cells[any(rng)];
    if ((a - b).norm() >= 15.0 && holds(a) && holds(b)) pairs.emplace_back(a, b);
  }
  std::printf("geb079 grid %d x %d x %d cells; routes: %zu pairs >= 15 m whose ends hold the hull\n", pick.size.x(), pick.size.y(),
              pick.size.z(), pairs.size());
  // The default search (exact / guided) at both clearances, and at 0.40 m with the jump tables
  // (CorridorConfig::jps_jump_tables) that a large prior map that does not change can afford.
  const struct {
    double clearance;
    int factor;
    bool tables;
  } rows[] = {{0.4, 1, false}, {0.4, 4, false}, {0.4, 1, true}, {0.4, 4, true}, {0.6, 1, false}, {0.6, 4, false}};
  for (const auto& row : rows) routeRow(*map, pairs, row.clearance, row.factor, row.tables);
}

struct Options {
  int repeat = 11;
  int routes = 24;
  std::string geb = AM_BENCH_GEB079;
  std::string config_dir;
};

// False (after the usage line) on an unknown flag or a flag without its value.
bool parseArgs(int argc, char** argv, Options* opt) {
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--repeat") && has_value) opt->repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--geb079") && has_value) opt->geb = argv[++i];
    else if (!std::strcmp(argv[i], "--config-dir") && has_value) opt->config_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--routes") && has_value) opt->routes = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: %s [--repeat N] [--config-dir DIR] [--geb079 PATH] [--routes N]\n", argv[0]);
      return false;
    }
  }
  return true;
}

// The S1 and S2 maps of the scenario files in config_dir; false (after the error) when one
// cannot be read.
bool loadScenarioMaps(const std::string& config_dir, MapSpec* s1, MapSpec* s2) {
  try {
    *s1 = io::loadMapSpecFromScenario(config_dir + "/scenarios/s1.yaml");
    *s2 = io::loadMapSpecFromScenario(config_dir + "/scenarios/s2a.yaml");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  return true;
}

struct FarEndCase {
  const char* name;
  Eigen::Vector3d s, g;
  CorridorConfig cfg;
};

// Load + cold corridor (inflation and surfaces included), median of max(3, repeat / 2) runs.
void farEndCase(const std::string& geb, const FarEndCase& c, int repeat) {
  std::vector<double> total, load;
  CorridorResult r;
  for (int i = 0; i < std::max(3, repeat / 2); ++i) {
    auto t0 = Clock::now();
    const auto map = OccupancyMap::loadBt(geb);
    auto t1 = Clock::now();
    const CorridorBuilder builder{c.cfg};  // cold: inflation and surfaces included
    CorridorRequest req;
    req.start = c.s;
    req.goal = c.g;
    r = builder.build(*map, req);
    auto t2 = Clock::now();
    load.push_back(ms(t0, t1));
    total.push_back(ms(t0, t2));
  }
  std::printf("geb079 %-8s %s -> %s (%.1f m, inflation %.2f m): status=%s polyhedra=%zu path_points=%zu\n"
              "         median load %.1f ms, load + corridor %.1f ms (search %.1f, decomposition %.1f)"
              "  [target <= 200 ms]\n",
              c.name, fmtv(c.s).c_str(), fmtv(c.g).c_str(), (c.g - c.s).norm(), c.cfg.inflation_radius,
              toString(r.status), r.polyhedra.size(), r.path.size(), median(load), median(total),
              r.search_time_ms, r.decomposition_time_ms);
  if (!r.ok()) std::printf("         reason: %s\n", r.reason.c_str());
}

// geb079: load + corridor between far ends. Two cases: the two ends of the central
// hallway (31 m; inflation 0.3 m, since at 0.4 m a cupboard at x ~ 11 m closes the
// hallway), and the extreme-x free cells of the largest free component (39 m, default
// inflation; that component includes the space around the building). False when the map
// has no free component.
bool farEndCases(const std::string& geb, int repeat) {
  const auto map0 = OccupancyMap::loadBt(geb);
  CorridorConfig hall_cfg;
  hall_cfg.inflation_radius = 0.3;
  Eigen::Vector3d fs, fg;
  if (!farFreePoints(inflate(*map0->occupancyGrid(), CorridorConfig{}.inflation_radius), &fs, &fg)) {
    std::printf("geb079: no free component found\n");
    return false;
  }
  const FarEndCase cases[] = {{"hallway", {-5.6, 0.0, 1.1}, {25.6, 0.0, 1.1}, hall_cfg},
                              {"extremes", fs, fg, CorridorConfig{}}};
  for (const FarEndCase& c : cases) farEndCase(geb, c, repeat);
  return true;
}

// distanceToObstacle, as the planner's clearance checks call it (S2 map, cap 1 m).
void distanceQueries() {
  const auto map = OccupancyMap::fromSpec(s2Spec());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-2.4, 2.4), uy(-3.4, 3.4), uz(-0.4, 2.9);
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < 10000; ++i) q.emplace_back(ux(rng), uy(rng), uz(rng));
  auto t0 = Clock::now();
  double sum = map->distanceToObstacle(q[0], 1.0);  // first call builds the distance transform
  auto t1 = Clock::now();
  for (const auto& p : q) sum += map->distanceToObstacle(p, 1.0);
  auto t2 = Clock::now();
  std::printf("distance S2 map: first call %.2f ms (distance transform), then %.2f us per query (mean %.3f m)\n",
              ms(t0, t1), 1e3 * ms(t1, t2) / double(q.size()), sum / double(q.size() + 1));
}

// Cloud insertion: 20,000 points on a 5 m sphere around the sensor, max range 5 m.
void cloudInsertion(int repeat) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d d(n01(rng), n01(rng), n01(rng));
    cloud.push_back(d.normalized() * 4.99);
  }
  std::vector<double> t;
  size_t occupied = 0;
  for (int i = 0; i < std::max(3, repeat / 2); ++i) {
    OccupancyMap map(Eigen::Vector3d::Constant(-6.0), Eigen::Vector3d::Constant(6.0), 0.1);
    CloudInsertConfig cfg;
    cfg.max_range = 5.0;
    auto t0 = Clock::now();
    map.insertCloud(cloud, Eigen::Vector3d::Zero(), cfg);
    t.push_back(ms(t0, Clock::now()));
    occupied = map.numOccupied();
  }
  std::printf("cloud    20000 points at 5 m, res 0.1 m, voxel-grid filter 0.1 m: median insertion %.1f ms"
              " (%zu occupied voxels)\n",
              median(t), occupied);
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parseArgs(argc, argv, &opt)) return 2;
  MapSpec s1 = s1Spec(), s2 = s2Spec();
  if (!opt.config_dir.empty() && !loadScenarioMaps(opt.config_dir, &s1, &s2)) return 2;
  corridorCase("S1", s1, {-1.0, 0.0, 0.6}, {1.2, 0.0, 1.4}, opt.repeat);
  corridorCase("S2", s2, {1.2, 2.4, 0.6}, {-1.6, -1.6, 1.2}, opt.repeat);

  if (opt.geb.empty()) {
    std::printf("geb079: skipped (--geb079 '')\n");
  } else {
    if (!farEndCases(opt.geb, opt.repeat)) return 1;
    // geb079 routes: seeded random pairs of free points at least 15 m apart at flight height
    // (z 0.7 .. 1.5 m) in the central hallway's free component at 0.4 m, as the building family
    // of am_bench_families draws them; corridors at the planner's two first search clearances
    // (0.40 m: polyhedron, 0.60 m: sphere) with the per-clearance grids prepared (once per map
    // revision in the planner). Unreachable pairs (mostly at 0.60 m) must be answered fast.
    routeCases(opt.geb, opt.routes);
  }

  distanceQueries();
  cloudInsertion(opt.repeat);
  return 0;
}
