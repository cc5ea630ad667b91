// am_bench_families: the issue-12 scene-family benchmark (Release build).
//   am_bench_families [--config-dir DIR] [--geb079 FILE.bt] [--scale K] [--family NAME] [--json OUT]
//                     [--max-time S] [--min-search-clearance M] [--verbose]
// (--min-search-clearance 0.4 searches at the configured inflation radius only: the behaviour
// before the search-clearance ladder.)
// Seeded generators (am_planning/scene_families.h) build instances that are feasible by
// construction: windows, recesses, pillar forests, slaloms, routes on the real building map
// geb079.bt and on the paper's two maps. Each instance is planned with the polyhedron and the
// sphere envelope (PlannerConfig defaults = config/planning.yaml); every success is
// re-verified against the exact geometry (hull vs boxes, or vs occupied voxels for .bt maps)
// every 10 ms. Prints one table (per family and envelope: instances, success %, failures by
// status, median/p95 total ms, median T, the smallest clearance, unsafe successes) and writes
// it as JSON (--json). Size: --scale 1 = 78 instances (two envelopes each), a few minutes.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner.h"
#include "am_planning/scene_families.h"
#include "am_planning/trajectory_audit.h"

using namespace am_planning;
namespace fam = am_planning::families;

namespace {

// <ws>/devel/lib/am_planning/<exe> -> <ws>/src/am_planning/.. (the workspace symlinks the
// package sources), else the current directory.
std::string defaultRepoDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    std::string p(buf, static_cast<size_t>(n));
    for (int up = 0; up < 4; ++up) p = p.substr(0, p.find_last_of('/'));
    const std::string c = p + "/src/am_planning/..";
    if (access((c + "/config/scenarios/s1.yaml").c_str(), R_OK) == 0) return c;
  }
  return ".";
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct Run {
  std::string family, label, envelope, status, reason;
  uint32_t seed{0};
  double total_ms{0}, nlp_ms{0}, T{NAN}, clearance{NAN}, route_m{0};
  int segments{0}, iterations{0};
  bool unsafe{false};
  std::string violation;
};

struct Summary {
  int instances{0}, success{0}, unsafe{0};
  std::map<std::string, int> failures;
  std::vector<double> total_ms, T;
  double min_clearance{NAN};
};

}  // namespace

int main(int argc, char** argv) {
  const std::string repo = defaultRepoDir();
  std::string config_dir = repo + "/config", geb = repo + "/am_mapping/test/data/geb079.bt", json_out, only;
  int scale = 1;
  double max_time = 0.0;
  double min_clearance = 0.0;  // PlannerConfig::min_search_clearance (0: from the robot)
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--config-dir" && has) config_dir = argv[++i];
    else if (a == "--geb079" && has) geb = argv[++i];
    else if (a == "--scale" && has) scale = std::max(1, std::atoi(argv[++i]));
    else if (a == "--family" && has) only = argv[++i];
    else if (a == "--json" && has) json_out = argv[++i];
    else if (a == "--max-time" && has) max_time = std::atof(argv[++i]);
    else if (a == "--min-search-clearance" && has) min_clearance = std::atof(argv[++i]);
    else if (a == "--verbose") verbose = true;
    else {
      std::fprintf(stderr,
                   "usage: am_bench_families [--config-dir DIR] [--geb079 FILE.bt] [--scale K] [--family NAME] "
                   "[--json OUT] [--max-time S] [--min-search-clearance M] [--verbose]\n");
      return 2;
    }
  }
  fam::FamilyConfig fc;
  std::vector<fam::SceneInstance> scenes;
  auto want = [&](const std::string& f) { return only.empty() || only == f; };
  try {
    fc.robot = io::loadRobotConfig(config_dir + "/robot.yaml");
    uint32_t seed = 1000;
    if (want("window"))
      for (int i = 0; i < 12 * scale; ++i) scenes.push_back(fam::makeWindow(fc, seed++, (i % 12) / 11.0));
    if (want("recess"))
      for (int i = 0; i < 12 * scale; ++i) scenes.push_back(fam::makeRecess(fc, seed++, i % 2 == 1));
    if (want("pillars"))
      for (int i = 0; i < 10 * scale; ++i) scenes.push_back(fam::makePillars(fc, seed++, 0.1 + 0.4 * (i % 10) / 9.0));
    if (want("slalom"))
      for (int i = 0; i < 15 * scale; ++i) scenes.push_back(fam::makeSlalom(fc, seed++, 1 + i % 15));
    if (want("building")) {
      am_mapping::MapSpec spec;
      auto map = std::shared_ptr<const am_mapping::OccupancyMap>(am_mapping::OccupancyMap::loadBt(geb));
      spec.bounds_min = map->boundsMin();
      spec.bounds_max = map->boundsMax();
      spec.resolution = map->resolution();
      spec.octomap_file = geb;
      const fam::RouteGenerator gen(fc, "building", spec, map, 15.0);
      for (int i = 0; i < 8 * scale; ++i) scenes.push_back(gen.make(seed++, false));
    }
    for (const char* p : {"s1", "s2a"}) {
      const std::string name = std::string("paper_") + p;
      if (!want(name)) continue;
      const io::Scenario sc = io::loadScenario(config_dir + "/scenarios/" + p + ".yaml");
      auto map = std::shared_ptr<const am_mapping::OccupancyMap>(am_mapping::OccupancyMap::fromSpec(sc.map));
      const fam::RouteGenerator gen(fc, name, sc.map, map, 2.5);
      for (int i = 0; i < 8 * scale; ++i) scenes.push_back(gen.make(seed++, i % 2 == 1));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "am_bench_families: %s\n", e.what());
    return 2;
  }

  std::vector<Run> runs;
  std::map<std::string, std::map<std::string, Summary>> table;
  std::vector<std::string> order;
  for (const auto& s : scenes) {
    if (std::find(order.begin(), order.end(), s.family) == order.end()) order.push_back(s.family);
    for (Envelope env : {Envelope::kPolyhedron, Envelope::kSphere}) {
      PlannerConfig pc;
      pc.envelope = env;
      if (max_time > 0.0) pc.max_solve_time_s = max_time;
      pc.min_search_clearance = min_clearance;
      const CoupledPlanner planner(fc.robot, pc);
      const PlanResult res = planner.plan(s.request, *s.occupancy);
      Run r;
      r.family = s.family;
      r.label = s.label;
      r.seed = s.seed;
      r.route_m = s.route_length_m;
      r.envelope = env == Envelope::kSphere ? "sphere" : "polyhedron";
      r.status = toString(res.status);
      r.reason = res.reason;
      r.total_ms = res.stats.total_time_ms;
      r.nlp_ms = res.stats.nlp_time_ms;
      r.segments = res.stats.segments;
      r.iterations = res.stats.iterations;
      if (res.ok()) {
        r.T = res.trajectory.duration();
        double hit_t = 0.0;
        r.clearance = fam::trajectoryClearance(fc.robot, res.trajectory, s.obstacles(), 0.01, &hit_t);
        const TrajectoryAudit a = auditTrajectory(fc.robot, pc.limits, s.request, res.trajectory, {}, 0.01);
        std::ostringstream v;
        if (r.clearance < 0) v << "hull meets an obstacle at t=" << hit_t << " s; ";
        if (!a.limitsWithin(0.01)) v << "limits exceeded; ";
        if (a.ee_position_error > 1e-3) v << "EE misses the goal by " << a.ee_position_error << " m; ";
        r.violation = v.str();
        r.unsafe = !r.violation.empty();
      }
      Summary& sm = table[s.family][r.envelope];
      ++sm.instances;
      if (res.ok()) {
        ++sm.success;
        sm.T.push_back(r.T);
        if (r.unsafe) ++sm.unsafe;
        sm.min_clearance = std::isnan(sm.min_clearance) ? r.clearance : std::min(sm.min_clearance, r.clearance);
      } else {
        ++sm.failures[r.status];
      }
      sm.total_ms.push_back(r.total_ms);
      if (verbose)
        std::printf("%-9s %-10s seed %u %-42s %-15s %8.1f ms segs %2d T %6.2f clr %6.3f %s%s\n", r.family.c_str(),
                    r.envelope.c_str(), r.seed, r.label.c_str(), r.status.c_str(), r.total_ms, r.segments, r.T,
                    r.clearance, res.ok() ? "" : r.reason.c_str(), r.violation.c_str());
      runs.push_back(r);
    }
  }

  std::printf("%-9s %-10s %5s %7s %7s %8s %8s %7s %8s  %s\n", "family", "envelope", "inst", "succ%", "unsafe",
              "med_ms", "p95_ms", "med_T", "min_clr", "failures");
  int unsafe_total = 0;
  std::ostringstream js;
  js << "{\n  \"command\": \"am_bench_families --scale " << scale << (min_clearance > 0 ? " --min-search-clearance " + jnum(min_clearance) : std::string())
     << "\",\n  \"families\": {";
  bool first_f = true;
  for (const auto& f : order) {
    js << (first_f ? "" : ",") << "\n    \"" << f << "\": {";
    first_f = false;
    bool first_e = true;
    for (const char* env : {"polyhedron", "sphere"}) {
      const Summary& sm = table[f][env];
      std::string fails;
      for (const auto& [k, v] : sm.failures) fails += k + ":" + std::to_string(v) + " ";
      const double pct = sm.instances ? 100.0 * sm.success / sm.instances : 0.0;
      std::printf("%-9s %-10s %5d %6.1f%% %7d %8.1f %8.1f %7.2f %8.3f  %s\n", f.c_str(), env, sm.instances, pct, sm.unsafe,
                  quantile(sm.total_ms, 0.5), quantile(sm.total_ms, 0.95), quantile(sm.T, 0.5), sm.min_clearance,
                  fails.c_str());
      unsafe_total += sm.unsafe;
      js << (first_e ? "" : ",") << "\n      \"" << env << "\": {\"instances\": " << sm.instances
         << ", \"success\": " << sm.success << ", \"success_pct\": " << jnum(pct) << ", \"unsafe\": " << sm.unsafe
         << ", \"median_total_ms\": " << jnum(quantile(sm.total_ms, 0.5))
         << ", \"p95_total_ms\": " << jnum(quantile(sm.total_ms, 0.95))
         << ", \"median_T_s\": " << jnum(quantile(sm.T, 0.5)) << ", \"min_clearance_m\": " << jnum(sm.min_clearance)
         << ", \"failures\": {";
      bool first_k = true;
      for (const auto& [k, v] : sm.failures) {
        js << (first_k ? "" : ", ") << "\"" << k << "\": " << v;
        first_k = false;
      }
      js << "}}";
      first_e = false;
    }
    js << "\n    }";
  }
  js << "\n  },\n  \"unsafe_successes\": " << unsafe_total << ",\n  \"runs\": [";
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    std::string reason = r.reason + r.violation;
    for (char& c : reason)
      if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) c = ' ';
    js << (i ? "," : "") << "\n    {\"family\": \"" << r.family << "\", \"seed\": " << r.seed << ", \"label\": \""
       << r.label << "\", \"envelope\": \"" << r.envelope << "\", \"status\": \"" << r.status
       << "\", \"total_ms\": " << jnum(r.total_ms) << ", \"nlp_ms\": " << jnum(r.nlp_ms)
       << ", \"segments\": " << r.segments << ", \"iterations\": " << r.iterations << ", \"T_s\": " << jnum(r.T)
       << ", \"clearance_m\": " << jnum(r.clearance) << ", \"route_m\": " << jnum(r.route_m)
       << ", \"unsafe\": " << (r.unsafe ? "true" : "false") << ", \"reason\": \"" << reason << "\"}";
  }
  js << "\n  ]\n}\n";
  std::printf("unsafe successes: %d\n", unsafe_total);
  if (!json_out.empty()) {
    std::ofstream o(json_out);
    if (!o) {
      std::fprintf(stderr, "am_bench_families: cannot write %s\n", json_out.c_str());
      return 2;
    }
    o << js.str();
  }
  return unsafe_total == 0 ? 0 : 1;
}
