// am_bench_random_worlds: the safety sweep of issue 11. Plans on N seeded random box worlds
// (random_world.h) with both envelopes and re-checks every success with the exact audit
// (hull vs boxes and vs occupied voxels every --dt). Prints one table and, with --json,
// writes the figures (success %, failures by status, unsafe successes, smallest separation).
//   am_bench_random_worlds [--worlds N] [--seed S] [--envelope polyhedron|sphere|both]
//                          [--threads K] [--max-time S] [--dt S] [--json FILE] [--list-failures 1]
// With --list-failures 1 every failed world is printed (seed, mode, status, reason), to rerun
// it alone with --seed S --worlds 1. Exit 1 when any success is unsafe.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/planner/planner.h"
#include "am_planning/scenes/random_world.h"
#include "tool_plan.h"

using namespace am_planning;

namespace {

struct Outcome {
  int mode{0};
  PlanStatus status{PlanStatus::kSolverFailure};
  SafetyVerdict verdict;
  double ms{0.0};
  bool valid{false};
  std::string reason;
};

struct Group {
  int instances{0}, successes{0}, unsafe{0};
  std::map<std::string, int> failures;
  double min_box_sep{TrajectoryAudit::kSeparationCap}, min_voxel_sep{TrajectoryAudit::kSeparationCap};
  std::vector<double> ms;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1) + 0.5)))];
}

const char* kModes[] = {"none", "fixed", "range"};

struct Options {
  int worlds{2000}, threads{2};
  uint32_t seed0{1};
  double max_time{2.0}, dt{0.01};
  std::string envelope{"both"}, json_file;
  bool list_failures{false};
};

/// Fills `o` from the command line (flag-value pairs); false (said on stderr) on bad arguments.
bool parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--worlds") o->worlds = std::max(1, std::atoi(v.c_str()));
    else if (a == "--seed") o->seed0 = static_cast<uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    else if (a == "--envelope") o->envelope = v;
    else if (a == "--threads") o->threads = std::max(1, std::atoi(v.c_str()));
    else if (a == "--max-time") o->max_time = std::atof(v.c_str());
    else if (a == "--dt") o->dt = std::atof(v.c_str());
    else if (a == "--json") o->json_file = v;
    else if (a == "--list-failures") o->list_failures = v == "1";
    else {
      std::fprintf(stderr, "usage: am_bench_random_worlds [--worlds N] [--seed S] [--envelope polyhedron|sphere|both] "
                           "[--threads K] [--max-time S] [--dt S] [--json FILE] [--list-failures 1]\n");
      return false;
    }
  }
  if ((argc - 1) % 2 != 0 || !(o->dt > 0.0) || !(o->max_time > 0.0) ||
      (o->envelope != "polyhedron" && o->envelope != "sphere" && o->envelope != "both")) {
    std::fprintf(stderr, "am_bench_random_worlds: bad arguments\n");
    return false;
  }
  return true;
}

/// Plans every world with `cfg` on --threads threads and judges each plan.
std::vector<Outcome> planWorlds(const Options& o, const RobotConfig& robot, const PlannerConfig& cfg) {
  const CoupledPlanner planner(robot, cfg);
  std::vector<Outcome> out(static_cast<size_t>(o.worlds));
  std::atomic<int> next{0};
  auto work = [&]() {
    for (int i = next++; i < o.worlds; i = next++) {
      const RandomWorld w = makeRandomWorld(o.seed0 + static_cast<uint32_t>(i), robot);
      Outcome& oc = out[static_cast<size_t>(i)];
      oc.mode = static_cast<int>(w.request.goal.mode);
      oc.valid = w.valid;
      if (!w.valid) continue;
      const auto map = am_mapping::OccupancyMap::fromSpec(w.map);
      const PlanResult r = planner.plan(w.request, *map);
      oc.status = r.status;
      oc.ms = r.stats.total_time_ms;
      oc.reason = r.reason;
      oc.verdict = judgePlan(robot, cfg, w, *map, r, o.dt);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < o.threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return out;
}

/// One line per valid world whose plan did not succeed: its seed (rerun it alone with
/// --seed S --worlds 1), direction mode, status and the planner's reason.
void listFailures(const Options& o, const char* ename, const std::vector<Outcome>& out) {
  for (size_t i = 0; i < out.size(); ++i) {
    const Outcome& oc = out[i];
    if (!oc.valid || oc.verdict.success) continue;
    std::printf("failure %s seed %u mode %s %s: %s\n", ename, o.seed0 + static_cast<uint32_t>(i), kModes[oc.mode],
                toString(oc.status), oc.reason.c_str());
  }
}

/// The valid worlds' outcomes by direction mode, and -1 = all.
std::map<int, Group> groupOutcomes(const std::vector<Outcome>& out) {
  std::map<int, Group> groups;
  for (const auto& o : out) {
    if (!o.valid) continue;
    for (int key : {o.mode, -1}) {
      Group& g = groups[key];
      ++g.instances;
      g.ms.push_back(o.ms);
      if (o.verdict.success) {
        ++g.successes;
        g.unsafe += o.verdict.unsafe ? 1 : 0;
        g.min_box_sep = std::min(g.min_box_sep, o.verdict.min_box_separation_m);
        g.min_voxel_sep = std::min(g.min_voxel_sep, o.verdict.min_voxel_separation_m);
      } else {
        ++g.failures[toString(o.status)];
      }
    }
  }
  return groups;
}

/// Prints the envelope's table (all, then each mode) and returns its JSON object's members.
std::string reportGroups(const char* ename, std::map<int, Group>& groups) {
  std::printf("%-10s %-6s %9s %9s %7s %10s %10s %9s %9s  failures\n", "envelope", "mode", "instances", "success%",
              "unsafe", "min_box_m", "min_vox_m", "ms_med", "ms_p95");
  std::string json;
  bool first = true;
  for (int key : {-1, 0, 1, 2}) {
    const Group& g = groups[key];
    const char* mname = key < 0 ? "all" : kModes[key];
    std::string fails, fjson;
    for (const auto& f : g.failures) {
      fails += f.first + " " + std::to_string(f.second) + "  ";
      fjson += std::string(fjson.empty() ? "" : ", ") + "\"" + f.first + "\": " + std::to_string(f.second);
    }
    const double rate = g.instances ? 100.0 * g.successes / g.instances : NAN;
    std::printf("%-10s %-6s %9d %9.1f %7d %10.4f %10.4f %9.1f %9.1f  %s\n", ename, mname, g.instances, rate, g.unsafe,
                g.min_box_sep, g.min_voxel_sep, percentile(g.ms, 0.5), percentile(g.ms, 0.95), fails.c_str());
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "\"%s\": {\"instances\": %d, \"successes\": %d, \"success_pct\": %.2f, \"unsafe_successes\": %d, "
                  "\"min_box_separation_m\": %.5f, \"min_voxel_separation_m\": %.5f, \"ms_median\": %.2f, \"ms_p95\": %.2f, ",
                  mname, g.instances, g.successes, rate, g.unsafe, g.min_box_sep, g.min_voxel_sep,
                  percentile(g.ms, 0.5), percentile(g.ms, 0.95));
    json += std::string(first ? "" : ", ") + buf + "\"failures\": {" + fjson + "}}";
    first = false;
  }
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseOptions(argc, argv, &o)) return 2;
  std::vector<Envelope> envs;
  if (o.envelope != "sphere") envs.push_back(Envelope::kPolyhedron);
  if (o.envelope != "polyhedron") envs.push_back(Envelope::kSphere);

  const RobotConfig robot;
  std::string json = "{\"worlds\": " + std::to_string(o.worlds) + ", \"seed\": " + std::to_string(o.seed0) +
                     ", \"dt_s\": " + std::to_string(o.dt) + ", \"max_time_s\": " + std::to_string(o.max_time) +
                     ", \"envelopes\": {";
  int total_unsafe = 0;
  for (size_t e = 0; e < envs.size(); ++e) {
    PlannerConfig cfg;
    cfg.envelope = envs[e];
    cfg.max_solve_time_s = o.max_time;
    cfg.corridor.jps_time_limit_s = o.max_time;
    const std::vector<Outcome> out = planWorlds(o, robot, cfg);
    const char* ename = tools::envelopeName(envs[e]);
    if (o.list_failures) listFailures(o, ename, out);
    std::map<int, Group> groups = groupOutcomes(out);
    total_unsafe += groups[-1].unsafe;
    json += std::string(e ? ", " : "") + "\"" + ename + "\": {" + reportGroups(ename, groups) + "}";
  }
  json += "}, \"unsafe_successes\": " + std::to_string(total_unsafe) + "}";
  if (!o.json_file.empty()) {
    std::ofstream f(o.json_file);
    f << json << "\n";
    if (!f) {
      std::fprintf(stderr, "am_bench_random_worlds: cannot write %s\n", o.json_file.c_str());
      return 2;
    }
  }
  std::printf("unsafe successes: %d\n", total_unsafe);
  return total_unsafe == 0 ? 0 : 1;
}
