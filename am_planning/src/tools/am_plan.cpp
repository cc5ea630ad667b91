// am_plan: plan one coupled trajectory for a scenario file and print one JSON object.
//   am_plan --scenario FILE.yaml [--envelope polyhedron|sphere] [--csv OUT.csv] [--dt 0.01] [--repeat N]
//           [--max-time S]
// --max-time overrides the wall-clock caps (planner.max_solve_time_s and the corridor's JPS
// limit) of the scenario: tests pass a generous value so their outcome never depends on load.
// Exit 0 on success, 1 when no feasible plan exists (reason given), 2 on bad input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner.h"
#include "am_planning/trajectory_audit.h"

using namespace am_planning;

namespace {

int usage(const std::string& why) {
  std::cerr << "am_plan: " << why << "\nusage: am_plan --scenario FILE.yaml [--envelope polyhedron|sphere] "
               "[--csv OUT.csv] [--dt 0.01] [--repeat N] [--max-time S]\n";
  return 2;
}

std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string jvec(const Eigen::Vector3d& v) { return "[" + jnum(v.x()) + ", " + jnum(v.y()) + ", " + jnum(v.z()) + "]"; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file, csv_file, envelope_arg;
  double dt = 0.01;
  int repeat = 1;
  double max_time = 0.0;  // 0: the scenario's caps
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(std::string("missing value after ") + name);
      return argv[++i];
    };
    try {
      if (a == "--scenario") scenario_file = next("--scenario");
      else if (a == "--envelope") envelope_arg = next("--envelope");
      else if (a == "--csv") csv_file = next("--csv");
      else if (a == "--dt") {
        const std::string v = next("--dt");
        dt = std::stod(v);
        if (!(dt > 0.0)) return usage("--dt must be > 0 (got " + v + ")");
      } else if (a == "--repeat") {
        const std::string v = next("--repeat");
        repeat = std::stoi(v);
        if (repeat < 1) return usage("--repeat must be >= 1 (got " + v + ")");
      } else if (a == "--max-time") {
        const std::string v = next("--max-time");
        max_time = std::stod(v);
        if (!(max_time > 0.0) || !std::isfinite(max_time)) return usage("--max-time must be > 0 s (got " + v + ")");
      } else if (a == "-h" || a == "--help") {
        usage("help");
        return 0;
      } else {
        return usage("unknown argument '" + a + "'");
      }
    } catch (const std::exception& e) {
      return usage(std::string("bad value for ") + a + ": " + e.what());
    }
  }
  if (scenario_file.empty()) return usage("--scenario is required");

  io::Scenario sc;
  std::unique_ptr<am_mapping::OccupancyMap> map;
  try {
    sc = io::loadScenario(scenario_file);
    if (!envelope_arg.empty()) sc.planner.envelope = io::parseEnvelope(envelope_arg, "command line", "--envelope");
    if (max_time > 0.0) {
      sc.planner.max_solve_time_s = max_time;
      sc.planner.corridor.jps_time_limit_s = max_time;
    }
    map = am_mapping::OccupancyMap::fromSpec(sc.map);
  } catch (const std::exception& e) {
    std::cerr << "am_plan: " << e.what() << "\n";
    std::cout << "{\"status\": \"invalid_input\", \"reason\": " << jstr(e.what()) << "}\n";
    return 2;
  }

  const CoupledPlanner planner(sc.robot, sc.planner);
  PlanResult res;
  std::vector<double> tc, tn, tt;
  for (int r = 0; r < repeat; ++r) {
    res = planner.plan(sc.request, *map);
    tc.push_back(res.stats.corridor_time_ms);
    tn.push_back(res.stats.nlp_time_ms);
    tt.push_back(res.stats.total_time_ms);
  }
  const PlanStats& st = res.stats;
  std::ostringstream js;
  js << "{\"scenario\": " << jstr(sc.name) << ", \"envelope\": "
     << jstr(sc.planner.envelope == Envelope::kSphere ? "sphere" : "polyhedron") << ", \"status\": "
     << jstr(toString(res.status)) << ", \"status_code\": " << static_cast<int>(res.status)
     << ", \"reason\": " << jstr(res.reason);
  js << ", \"arrival_time_s\": " << jnum(res.ok() ? st.arrival_time_s : NAN)
     << ", \"path_length_m\": " << jnum(res.ok() ? st.path_length_m : NAN);
  js << ", \"time_ms\": {\"corridor\": " << jnum(median(tc)) << ", \"nlp\": " << jnum(median(tn))
     << ", \"total\": " << jnum(median(tt)) << "}, \"repeat\": " << repeat;
  js << ", \"iterations\": " << st.iterations << ", \"segments\": " << st.segments
     << ", \"refinements\": " << st.refinements << ", \"search_clearance_m\": " << jnum(st.search_clearance_m)
     << ", \"corridor_attempts\": " << st.corridor_attempts;
  js << ", \"cost\": {\"x\": " << jnum(st.cost_x) << ", \"psi\": " << jnum(st.cost_psi) << ", \"theta\": "
     << jnum(st.cost_theta) << "}";
  js << ", \"min_clearance_m\": " << jnum(res.ok() ? st.min_clearance_m : NAN)
     << ", \"max_violation\": " << jnum(st.max_violation);
  if (res.ok()) {
    const CoupledState end = res.trajectory.sample(sc.robot, res.trajectory.duration());
    js << ", \"ee_final\": {\"position\": " << jvec(end.ee_position) << ", \"direction\": " << jvec(end.ee_direction)
       << "}";
    // Independent audit at 1 ms: limits, start/end states, hull against the boxes themselves.
    const TrajectoryAudit a = auditTrajectory(sc.robot, sc.planner.limits, sc.request, res.trajectory, sc.map.boxes, 1e-3);
    js << ", \"audit\": {\"dt\": 0.001, \"max_velocity_ratio\": " << jnum(a.max_velocity_ratio)
       << ", \"max_acceleration_ratio\": " << jnum(a.max_acceleration_ratio)
       << ", \"max_yaw_rate_ratio\": " << jnum(a.max_yaw_rate_ratio)
       << ", \"max_joint_rate_ratio\": " << jnum(a.max_joint_rate_ratio)
       << ", \"joint_limit_excess\": " << jnum(a.max_joint_limit_excess) << ", \"start_error\": " << jnum(a.start_error)
       << ", \"end_rate\": " << jnum(a.end_rate) << ", \"ee_position_error_m\": " << jnum(a.ee_position_error)
       << ", \"ee_direction_error_deg\": " << jnum(a.ee_direction_error_deg)
       << ", \"ee_direction_range_excess\": " << jnum(a.ee_direction_range_excess)
       << ", \"box_collisions\": " << a.box_collisions << "}";
  } else {
    js << ", \"ee_final\": null";
  }
  js << "}";
  std::cout << js.str() << std::endl;

  if (res.ok() && !csv_file.empty()) {
    std::ofstream f(csv_file);
    if (!f) {
      std::cerr << "am_plan: cannot write --csv file '" << csv_file << "'\n";
      return 2;
    }
    f << "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate,theta1,theta2,theta1_rate,theta2_rate,ee_x,ee_y,ee_z,ee_dx,ee_dy,ee_dz\n";
    const double T = res.trajectory.duration();
    const int steps = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
    char buf[1024];
    for (int k = 0; k <= steps; ++k) {
      const double t = std::min(T, k * dt);
      const CoupledState s = res.trajectory.sample(sc.robot, t);
      std::snprintf(buf, sizeof buf,
                    "%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n",
                    t, s.position.x(), s.position.y(), s.position.z(), s.velocity.x(), s.velocity.y(), s.velocity.z(),
                    s.acceleration.x(), s.acceleration.y(), s.acceleration.z(), s.yaw, s.yaw_rate, s.joints(0),
                    s.joints(1), s.joint_rates(0), s.joint_rates(1), s.ee_position.x(), s.ee_position.y(),
                    s.ee_position.z(), s.ee_direction.x(), s.ee_direction.y(), s.ee_direction.z());
      f << buf;
    }
  }
  if (res.ok()) return 0;
  return res.status == PlanStatus::kInvalidRequest ? 2 : 1;
}
