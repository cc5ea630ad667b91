// am_bench_planner: the issue-3 target figures on the shipped scenarios (Release build).
//   am_bench_planner [--config-dir DIR] [--runs N]   (default DIR: the repo config/ next to the workspace)
// Prints one line per (scenario, envelope): status, median corridor / NLP / total compute
// (ms), arrival time, path length, end-effector errors, and the target it is held to.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner.h"

using namespace am_planning;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}
// <ws>/devel/lib/am_planning/<exe> -> <ws>/src/am_planning/../config (the workspace symlinks
// the package sources), else ./config.
std::string defaultConfigDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    std::string p(buf, static_cast<size_t>(n));
    for (int up = 0; up < 4; ++up) p = p.substr(0, p.find_last_of('/'));
    const std::string c = p + "/src/am_planning/../config";
    if (access((c + "/scenarios/s1.yaml").c_str(), R_OK) == 0) return c;
  }
  return "config";
}
}  // namespace

int main(int argc, char** argv) {
  std::string dir = defaultConfigDir();
  int runs = 21;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--config-dir") dir = argv[i + 1];
    else if (a == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "usage: am_bench_planner [--config-dir DIR] [--runs N]\n");
      return 2;
    }
  }
  struct Case {
    const char* scenario;
    Envelope env;
    const char* target;
  };
  const std::vector<Case> cases = {
      {"s1", Envelope::kPolyhedron, "success, T<=14.67 s, path<=3.60 m, total<=50 ms (aim 10)"},
      {"s1", Envelope::kSphere, "success or explicit failure; T above the polyhedron's"},
      {"s2a", Envelope::kPolyhedron, "success, |dx_e|<=1 mm, angle<=0.1 deg, T<=18.55 s, total<=100 ms (aim 25)"},
      {"s2a", Envelope::kSphere, "success or explicit failure"},
      {"s2b", Envelope::kPolyhedron, "success, a_e(T) inside the range"},
      {"s2b", Envelope::kSphere, "success or explicit failure"},
  };
  std::printf("%-4s %-10s %-8s %9s %9s %9s %8s %8s %5s %5s %10s %10s  target\n", "scen", "envelope", "status",
              "corr_ms", "nlp_ms", "total_ms", "T_s", "path_m", "iters", "segs", "ee_err_mm", "dir_err");
  int bad = 0;
  for (const Case& c : cases) {
    io::Scenario sc;
    try {
      sc = io::loadScenario(dir + "/scenarios/" + c.scenario + ".yaml");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    sc.planner.envelope = c.env;
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    const CoupledPlanner planner(sc.robot, sc.planner);
    std::vector<double> tc, tn, tt;
    PlanResult res;
    for (int r = 0; r < runs; ++r) {
      res = planner.plan(sc.request, *map);
      tc.push_back(res.stats.corridor_time_ms);
      tn.push_back(res.stats.nlp_time_ms);
      tt.push_back(res.stats.total_time_ms);
    }
    double ee_err = NAN, dir_err = NAN;
    if (res.ok()) {
      const CoupledState e = res.trajectory.sample(sc.robot, res.trajectory.duration());
      ee_err = 1e3 * (e.ee_position - sc.request.goal.position).norm();
      const EeGoal& g = sc.request.goal;
      if (g.mode == DirectionMode::kFixed)
        dir_err = std::acos(std::clamp(e.ee_direction.dot(g.direction.normalized()), -1.0, 1.0)) * 180.0 / M_PI;  // deg
      else if (g.mode == DirectionMode::kRange) {
        dir_err = 0.0;  // largest excess outside the range
        for (int k = 0; k < 3; ++k)
          dir_err = std::max({dir_err, e.ee_direction(k) - g.direction_max(k), g.direction_min(k) - e.ee_direction(k)});
      }
    } else if (c.env == Envelope::kPolyhedron) {
      ++bad;
    }
    std::printf("%-4s %-10s %-8s %9.2f %9.2f %9.2f %8.2f %8.2f %5d %5d %10.2e %10.2e  %s\n", c.scenario,
                c.env == Envelope::kSphere ? "sphere" : "polyhedron", res.ok() ? "success" : toString(res.status),
                median(tc), median(tn), median(tt), res.ok() ? res.stats.arrival_time_s : NAN,
                res.ok() ? res.stats.path_length_m : NAN, res.stats.iterations, res.stats.segments, ee_err, dir_err,
                c.target);
    if (!res.ok()) std::printf("     reason: %s\n", res.reason.c_str());
  }
  std::printf("(medians of %d runs; dir_err: degrees for a fixed direction, largest component excess for a range)\n", runs);
  return bad == 0 ? 0 : 1;
}
