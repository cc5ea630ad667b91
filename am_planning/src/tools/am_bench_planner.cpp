// am_bench_planner: the planner's evidence for `make bench` (Release build), one JSON object
// on stdout per call. Timings are medians (and p95) over --runs calls on this machine.
//   am_bench_planner --suite SUITE [--config-dir DIR] [--runs N] [--max-time S] [options]
// Suites (the keys of docs/results.json they feed):
//   scenario --scenario s1|s2a|s2b   {polyhedron: ENTRY, sphere: ENTRY}   (paper Tables I, II, S2-B)
//   table3                           [ENTRY + weights] on S2-A: the paper's weight ablation
//   table4 [--l4 1,0.1,...]          [ENTRY + l4] on S2-A: the time-weight sweep
//   scaling [--gates 1,2,...]        [{gates, polyhedra, ms_median, ms_p95, ...}] on generated slaloms
//   replan --lead-time S             {ms_median, ms_p95, ms_max, accepted_fraction, ...}: replans
//                                    from states along the S2-A plan to moved goals
//   profile --scenario s1|s2a|s2b|slalomN  {scene, runs, polyhedra, iterations, refinements, windows, ms_total,
//                                    ms_corridor, ms_nlp, ms_audit, ms_rest (= total - the others: end
//                                    configuration, time allocation, verification)}: the polyhedron
//                                    envelope only, for the profile stage (issue 20; run under perf)
// ENTRY: status, reason, T (s), path_m, ms_corridor / ms_nlp / ms_total (medians), ms_total_p95,
// C_x (m^2/s^5), C_psi (rad^2/s), C_theta (rad^2/s) (the unweighted integrals of eq. 20a),
// J = l1 C_x + l2 C_psi + l3 C_theta + l4 T with `weights`, segments, iterations, end-effector
// errors and the smallest hull clearance to the corridor.
// --max-time (default 10 s) replaces the wall-clock caps, so outcomes do not depend on load.
// Exit 0 when every call could be made (plan failures are data), 2 on bad input.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner/planner.h"
#include "tool_json.h"
#include "tool_paths.h"
#include "tool_plan.h"

using namespace am_planning;
using am_planning::tools::jnum;
using am_planning::tools::jstr;
using am_planning::tools::jvec;
using am_planning::tools::median;
using am_planning::tools::quantile;

namespace {

struct Options {
  std::string suite;
  std::string config_dir;
  std::string scenario{"s1"};
  int runs{21};
  double max_time{10.0};
  double lead_time{-1.0};
  std::vector<double> l4{1.0, 1e-1, 1e-2, 1e-3, 1e-4};
  std::vector<double> gates{1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 18, 20};
};


std::vector<double> parseList(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    const double v = std::stod(item, &used);
    if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument("'" + item + "' is not a number");
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument("empty list");
  return out;
}

io::Scenario load(const Options& o, const std::string& name) {
  io::Scenario sc = io::loadScenario(o.config_dir + "/scenarios/" + name + ".yaml");
  sc.planner.max_solve_time_s = o.max_time;
  sc.planner.corridor.jps_time_limit_s = o.max_time;
  return sc;
}

using tools::Measured;

Measured measure(const io::Scenario& sc, const PlanRequest& request, const am_mapping::OccupancyMap& map, int runs) {
  const CoupledPlanner planner(sc.robot, sc.planner);
  return tools::measure(planner, request, map, runs);
}

std::string weightsJson(const CostWeights& w) {
  return "[" + jnum(w.jerk) + ", " + jnum(w.yaw_rate) + ", " + jnum(w.joint_rate) + ", " + jnum(w.time) + "]";
}

/// The ENTRY fields (without braces) of one measured case.
std::string entryFields(const io::Scenario& sc, const PlanRequest& request, const Measured& m) {
  const PlanResult& r = m.res;
  const PlanStats& st = r.stats;
  const CostWeights& w = sc.planner.weights;
  const bool ok = r.ok();
  std::ostringstream js;
  js << "\"status\": " << jstr(ok ? "success" : toString(r.status)) << ", \"reason\": " << jstr(r.reason)
     << ", \"weights\": " << weightsJson(w) << ", \"runs\": " << m.total_ms.size();
  js << ", \"ms_corridor\": " << jnum(median(m.corridor_ms)) << ", \"ms_nlp\": " << jnum(median(m.nlp_ms))
     << ", \"ms_total\": " << jnum(median(m.total_ms)) << ", \"ms_total_p95\": " << jnum(quantile(m.total_ms, 0.95));
  const double nan = NAN;
  js << ", \"T\": " << jnum(ok ? st.arrival_time_s : nan) << ", \"path_m\": " << jnum(ok ? st.path_length_m : nan)
     << ", \"C_x\": " << jnum(ok ? st.cost_x : nan) << ", \"C_psi\": " << jnum(ok ? st.cost_psi : nan)
     << ", \"C_theta\": " << jnum(ok ? st.cost_theta : nan) << ", \"J\": "
     << jnum(ok ? w.jerk * st.cost_x + w.yaw_rate * st.cost_psi + w.joint_rate * st.cost_theta + w.time * st.arrival_time_s
                : nan);
  js << ", \"segments\": " << st.segments << ", \"polyhedra\": " << r.corridor.polyhedra.size()
     << ", \"iterations\": " << st.iterations << ", \"min_clearance_m\": " << jnum(ok ? st.min_clearance_m : nan);
  double ee_err = nan, dir_err = nan, range_excess = nan;
  if (ok) {
    const CoupledState e = r.trajectory.sample(sc.robot, r.trajectory.duration());
    const EeGoal& g = request.goal;
    ee_err = (e.ee_position - g.position).norm();
    if (g.mode == DirectionMode::kFixed)
      dir_err = std::acos(std::clamp(e.ee_direction.dot(g.direction.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
    if (g.mode == DirectionMode::kRange) {
      range_excess = 0.0;
      for (int k = 0; k < 3; ++k)
        range_excess = std::max({range_excess, e.ee_direction(k) - g.direction_max(k), g.direction_min(k) - e.ee_direction(k)});
    }
  }
  js << ", \"ee_error_m\": " << jnum(ee_err) << ", \"direction_error_deg\": " << jnum(dir_err)
     << ", \"direction_range_excess\": " << jnum(range_excess);
  return js.str();
}

std::string suiteScenario(const Options& o) {
  std::ostringstream js;
  js << "{";
  const Envelope envs[2] = {Envelope::kPolyhedron, Envelope::kSphere};
  for (int i = 0; i < 2; ++i) {
    io::Scenario sc = load(o, o.scenario);
    sc.planner.envelope = envs[i];
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    const Measured m = measure(sc, sc.request, *map, o.runs);
    js << (i ? ", " : "") << jstr(i ? "sphere" : "polyhedron") << ": {" << entryFields(sc, sc.request, m) << "}";
  }
  return js.str() + "}";
}

std::string suiteTable3(const Options& o) {
  const double rows[5][4] = {{10, 10, 10, 1}, {0, 10, 10, 1}, {10, 0, 10, 1}, {10, 10, 0, 1}, {10, 10, 10, 0}};
  std::ostringstream js;
  js << "[";
  for (int i = 0; i < 5; ++i) {
    io::Scenario sc = load(o, "s2a");
    sc.planner.weights = CostWeights{rows[i][0], rows[i][1], rows[i][2], rows[i][3]};
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    js << (i ? ", " : "") << "{" << entryFields(sc, sc.request, measure(sc, sc.request, *map, o.runs)) << "}";
  }
  return js.str() + "]";
}

std::string suiteTable4(const Options& o) {
  std::ostringstream js;
  js << "[";
  for (size_t i = 0; i < o.l4.size(); ++i) {
    io::Scenario sc = load(o, "s2a");
    sc.planner.weights.time = o.l4[i];
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    js << (i ? ", " : "") << "{\"l4\": " << jnum(o.l4[i]) << ", "
       << entryFields(sc, sc.request, measure(sc, sc.request, *map, o.runs)) << "}";
  }
  return js.str() + "]";
}

/// A slalom of `gates` walls (0: the empty hall) across a 4 m wide, 3 m high hall along +x, each wall leaving a
/// 1.5 m gap on alternating sides; start 1 m before the first wall, end-effector goal (position
/// only) 1 m past the last. Uses S1's robot, limits and weights.
io::Scenario slalom(const Options& o, int gates) {
  io::Scenario sc = load(o, "s1");
  const double spacing = 1.6, thickness = 0.3;
  const double length = spacing * (gates + 1);
  sc.name = "slalom" + std::to_string(gates);
  sc.map.bounds_min = Eigen::Vector3d(-1.0, -2.0, -0.5);
  sc.map.bounds_max = Eigen::Vector3d(length + 1.0, 2.0, 2.5);
  sc.map.octomap_file.clear();
  sc.map.boxes.clear();
  for (int i = 0; i < gates; ++i) {
    am_mapping::BoxObstacle b;
    const double x = spacing * (i + 1);
    const bool from_left = i % 2 == 0;
    b.min = Eigen::Vector3d(x - 0.5 * thickness, from_left ? 2.1 - 2.6 : -2.1, -0.6);
    b.max = Eigen::Vector3d(x + 0.5 * thickness, from_left ? 2.1 : -2.1 + 2.6, 2.6);
    sc.map.boxes.push_back(b);
  }
  sc.request.start = StartState{};
  sc.request.start.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  sc.request.goal = EeGoal{};
  sc.request.goal.position = Eigen::Vector3d(length, 0.0, 1.0);
  return sc;
}

/// The polyhedron planner on one scene (a scenario, or slalomN: the scaling suite's slalom of N
/// walls), the median time of each pipeline stage over --runs calls.
std::string suiteProfile(const Options& o) {
  const bool is_slalom = o.scenario.rfind("slalom", 0) == 0;
  io::Scenario sc = is_slalom ? slalom(o, std::stoi(o.scenario.substr(6))) : load(o, o.scenario);
  sc.planner.envelope = Envelope::kPolyhedron;
  const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
  const Measured m = measure(sc, sc.request, *map, o.runs);
  std::vector<double> rest;
  for (size_t i = 0; i < m.total_ms.size(); ++i) rest.push_back(m.total_ms[i] - m.corridor_ms[i] - m.nlp_ms[i] - m.audit_ms[i]);
  const PlanStats& st = m.res.stats;
  std::ostringstream js;
  js << "{\"scene\": " << jstr(o.scenario) << ", \"status\": " << jstr(m.res.ok() ? "success" : toString(m.res.status))
     << ", \"runs\": " << o.runs << ", \"polyhedra\": " << m.res.corridor.polyhedra.size()
     << ", \"iterations\": " << st.iterations << ", \"refinements\": " << st.refinements << ", \"windows\": " << st.windows
     << ", \"ms_total\": " << jnum(median(m.total_ms)) << ", \"ms_total_p95\": " << jnum(quantile(m.total_ms, 0.95))
     << ", \"ms_corridor\": " << jnum(median(m.corridor_ms)) << ", \"ms_nlp\": " << jnum(median(m.nlp_ms))
     << ", \"ms_audit\": " << jnum(median(m.audit_ms)) << ", \"ms_rest\": " << jnum(median(rest)) << "}";
  return js.str();
}

std::string suiteScaling(const Options& o) {
  std::ostringstream js;
  js << "[";
  for (size_t i = 0; i < o.gates.size(); ++i) {
    const int gates = static_cast<int>(o.gates[i]);
    const io::Scenario sc = slalom(o, gates);
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    const Measured m = measure(sc, sc.request, *map, o.runs);
    js << (i ? ", " : "") << "{\"gates\": " << gates << ", \"polyhedra\": " << m.res.corridor.polyhedra.size()
       << ", \"ms_median\": " << jnum(median(m.total_ms)) << ", \"ms_p95\": " << jnum(quantile(m.total_ms, 0.95))
       << ", \"ms_nlp_median\": " << jnum(median(m.nlp_ms)) << ", \"ms_corridor_median\": " << jnum(median(m.corridor_ms))
       << ", \"status\": " << jstr(m.res.ok() ? "success" : toString(m.res.status)) << ", \"reason\": "
       << jstr(m.res.reason) << ", \"segments\": " << m.res.stats.segments << ", \"T\": "
       << jnum(m.res.ok() ? m.res.stats.arrival_time_s : NAN) << ", \"runs\": " << o.runs << "}";
  }
  return js.str() + "]";
}

/// Replans from the reference state at 6 instants along the S2-A plan (10 % .. 85 % of T) to
/// the goal and to the goal moved 0.15 m along +-x, +-y, +z: 36 calls.
std::string suiteReplan(const Options& o) {
  io::Scenario sc = load(o, "s2a");
  const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
  const CoupledPlanner planner(sc.robot, sc.planner);
  const PlanResult base = planner.plan(sc.request, *map);
  if (!base.ok()) throw std::runtime_error(std::string("S2-A does not plan: ") + base.reason);
  const double T = base.trajectory.duration();
  const std::vector<double> fractions{0.10, 0.25, 0.40, 0.55, 0.70, 0.85};
  const std::vector<Eigen::Vector3d> moves{{0, 0, 0}, {0.15, 0, 0}, {-0.15, 0, 0}, {0, 0.15, 0}, {0, -0.15, 0}, {0, 0, 0.15}};
  std::vector<double> ms;
  int ok = 0, accepted = 0;
  std::ostringstream failures;
  int n_fail = 0;
  for (double f : fractions) {
    const CoupledState s = base.trajectory.sample(sc.robot, f * T);
    for (const Eigen::Vector3d& d : moves) {
      PlanRequest req = sc.request;
      req.start = startStateFrom(s);
      req.goal.position += d;
      const PlanResult r = planner.plan(req, *map);
      ms.push_back(r.stats.total_time_ms);
      if (r.ok()) ++ok;
      if (r.ok() && r.stats.total_time_ms <= 1e3 * o.lead_time) ++accepted;
      if (!r.ok())
        failures << (n_fail++ ? ", " : "") << "{\"fraction_of_T\": " << jnum(f) << ", \"goal_move\": " << jvec(d)
                 << ", \"status\": " << jstr(toString(r.status)) << ", \"reason\": " << jstr(r.reason) << "}";
    }
  }
  const double n = static_cast<double>(ms.size());
  std::ostringstream js;
  js << "{\"calls\": " << ms.size() << ", \"ms_median\": " << jnum(median(ms)) << ", \"ms_p95\": "
     << jnum(quantile(ms, 0.95)) << ", \"ms_max\": " << jnum(*std::max_element(ms.begin(), ms.end()))
     << ", \"replan_lead_time_s\": " << jnum(o.lead_time) << ", \"success_fraction\": " << jnum(ok / n)
     << ", \"accepted_fraction\": " << jnum(accepted / n) << ", \"states_fraction_of_T\": [";
  for (size_t i = 0; i < fractions.size(); ++i) js << (i ? ", " : "") << jnum(fractions[i]);
  js << "], \"goal_moves_m\": [";
  for (size_t i = 0; i < moves.size(); ++i) js << (i ? ", " : "") << jvec(moves[i]);
  js << "], \"failures\": [" << failures.str() << "]}";
  return js.str();
}

int usage(const std::string& why) {
  std::cerr << "am_bench_planner: " << why
            << "\nusage: am_bench_planner --suite scenario|table3|table4|scaling|replan|profile [--config-dir DIR] [--runs N]"
               " [--max-time S] [--scenario s1|s2a|s2b|slalomN] [--l4 a,b,..] [--gates a,b,..] [--lead-time S]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.config_dir = tools::defaultRepoDir() + "/config";
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) return usage("missing value after " + a);
      const std::string v = argv[++i];
      if (a == "--suite") o.suite = v;
      else if (a == "--config-dir") o.config_dir = v;
      else if (a == "--scenario") o.scenario = v;
      else if (a == "--runs") o.runs = std::stoi(v);
      else if (a == "--max-time") o.max_time = std::stod(v);
      else if (a == "--lead-time") o.lead_time = std::stod(v);
      else if (a == "--l4") o.l4 = parseList(v);
      else if (a == "--gates") o.gates = parseList(v);
      else return usage("unknown argument '" + a + "'");
    }
  } catch (const std::exception& e) {
    return usage(std::string("bad value: ") + e.what());
  }
  if (o.runs < 1) return usage("--runs must be >= 1");
  if (!(o.max_time > 0.0)) return usage("--max-time must be > 0 s");
  for (double g : o.gates)
    if (g < 0 || g > 60 || g != std::floor(g)) return usage("--gates takes whole numbers 0..60");
  try {
    std::string out;
    if (o.suite == "scenario") out = suiteScenario(o);
    else if (o.suite == "table3") out = suiteTable3(o);
    else if (o.suite == "table4") out = suiteTable4(o);
    else if (o.suite == "scaling") out = suiteScaling(o);
    else if (o.suite == "profile") out = suiteProfile(o);
    else if (o.suite == "replan") {
      if (!(o.lead_time > 0.0)) return usage("--suite replan needs --lead-time S > 0 (planning.yaml replan_lead_time)");
      out = suiteReplan(o);
    } else {
      return usage("--suite is required (scenario, table3, table4, scaling, replan, profile)");
    }
    std::cout << out << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "am_bench_planner: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
