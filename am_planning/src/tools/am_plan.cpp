// am_plan: plan one coupled trajectory for a scenario file and print one JSON object.
//   am_plan --scenario FILE.yaml [--envelope polyhedron|sphere] [--csv OUT.csv] [--dt 0.01] [--repeat N]
//           [--max-time S] [--geometry OUT.json] [--snapshots N] [--diagnostics]
//           [--urdf ARM.urdf [--base-link NAME] [--tip-link NAME]]
// --geometry writes the scene for figures (bounds, boxes, corridor polyhedra A v <= b, path,
// limits, the world hull vertices at N = --snapshots (default 6) instants from 0 to T).
// --max-time overrides the wall-clock caps (planner.max_solve_time_s and the corridor's JPS
// limit) of the scenario: tests pass a generous value so their outcome never depends on load.
// --diagnostics prints the planner's diagnostic lines (initial times, NLP rounds, violated
// samples) on stderr, each prefixed by "[planner] "; stdout is the same JSON.
// --urdf takes the arm from a URDF (the chain from --base-link, default base_link, to
// --tip-link, default end_effector) instead of the scenario's robot.yaml: its geometry and joint
// limits, and each joint's rate limit capped by the URDF velocity. Any serial chain of revolute
// joints (issue 22); the scenario's start.joints (and limits.joint_rate_max) then have one entry
// per joint of it. A chain the reader refuses ends with the reason (exit 2).
// Exit 0 on success, 1 when no feasible plan exists (reason given), 2 on bad input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/io/urdf_chain.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"
#include "tool_json.h"
#include "tool_plan.h"

using namespace am_planning;
using am_planning::tools::envelopeName;
using am_planning::tools::jlist;
using am_planning::tools::jnum;
using am_planning::tools::jstr;
using am_planning::tools::jvec;
using am_planning::tools::median;

namespace {

int usage(const std::string& why) {
  std::cerr << "am_plan: " << why << "\nusage: am_plan --scenario FILE.yaml [--envelope polyhedron|sphere] "
               "[--csv OUT.csv] [--dt 0.01] [--repeat N] [--max-time S] [--geometry OUT.json] [--snapshots N] "
               "[--diagnostics] [--urdf ARM.urdf [--base-link NAME] [--tip-link NAME]]\n";
  return 2;
}

std::string jmat(const Eigen::Matrix3d& m) {
  return "[" + jvec(m.row(0).transpose()) + ", " + jvec(m.row(1).transpose()) + ", " + jvec(m.row(2).transpose()) + "]";
}

// The scene of a result for figures: map bounds, obstacle boxes, the corridor polyhedra
// (A v <= b), the searched path, limits, and the robot hull (world vertices: body points,
// shoulder, elbow, end-effector) at `snapshots` evenly spaced instants from 0 to T.
std::string geometryJson(const io::Scenario& sc, const PlanResult& res, int snapshots) {
  std::ostringstream g;
  g << "{\"scenario\": " << jstr(sc.name) << ", \"envelope\": "
    << jstr(envelopeName(sc.planner.envelope))
    << ", \"sphere_radius_m\": " << jnum(sc.planner.sphere_radius) << ", \"bounds\": {\"min\": " << jvec(sc.map.bounds_min)
    << ", \"max\": " << jvec(sc.map.bounds_max) << "}, \"boxes\": [";
  for (size_t i = 0; i < sc.map.boxes.size(); ++i) {
    const auto& b = sc.map.boxes[i];
    g << (i ? ", " : "") << "{\"min\": " << jvec(b.min) << ", \"max\": " << jvec(b.max) << ", \"yaw\": " << jnum(b.yaw)
      << "}";
  }
  g << "], \"corridor\": [";
  for (size_t i = 0; i < res.corridor.polyhedra.size(); ++i) {
    const auto& p = res.corridor.polyhedra[i];
    g << (i ? ", " : "") << "{\"A\": [";
    for (int f = 0; f < p.numFaces(); ++f) g << (f ? ", " : "") << jvec(p.A.row(f).transpose());
    g << "], \"b\": [";
    for (int f = 0; f < p.numFaces(); ++f) g << (f ? ", " : "") << jnum(p.b(f));
    g << "], \"seed\": " << jvec(p.seed) << "}";
  }
  g << "], \"path\": [";
  for (size_t i = 0; i < res.corridor.path.size(); ++i) g << (i ? ", " : "") << jvec(res.corridor.path[i]);
  const DynamicLimits& l = sc.planner.limits;
  g << "], \"limits\": {\"v_max\": " << jvec(l.v_max) << ", \"a_max\": " << jvec(l.a_max)
    << ", \"yaw_rate_max\": " << jnum(l.yaw_rate_max) << ", \"joint_rate_max\": " << jlist(l.joint_rate_max)
    << ", \"joint_min\": " << jlist(sc.robot.jointMin()) << ", \"joint_max\": " << jlist(sc.robot.jointMax())
    << "}, \"goal\": " << jvec(sc.request.goal.position) << ", \"snapshots\": [";
  if (res.ok()) {
    const double T = res.trajectory.duration();
    for (int k = 0; k < snapshots; ++k) {
      const double t = snapshots > 1 ? T * k / (snapshots - 1) : 0.0;
      const CoupledState s = res.trajectory.sample(sc.robot, t);
      g << (k ? ", " : "") << "{\"t\": " << jnum(t) << ", \"position\": " << jvec(s.position) << ", \"R\": "
        << jmat(s.R_W_B) << ", \"hull\": [";
      const auto verts = robotHullVerticesBody(sc.robot, s.joints);
      for (size_t v = 0; v < verts.size(); ++v) g << (v ? ", " : "") << jvec(s.position + s.R_W_B * verts[v]);
      g << "], \"body_vertex_count\": " << sc.robot.body_vertices.size() << "}";
    }
  }
  g << "]}";
  return g.str();
}

std::string auditJson(const TrajectoryAudit& a) {
  std::ostringstream js;
  const std::string why = a.firstViolation();
  js << "{\"dt\": " << jnum(a.dt) << ", \"samples\": " << a.samples << ", \"passed\": " << (why.empty() ? "true" : "false")
     << ", \"first_violation\": " << (why.empty() ? std::string("null") : jstr(why))
     << ", \"max_velocity_ratio\": " << jnum(a.max_velocity_ratio)
     << ", \"max_acceleration_ratio\": " << jnum(a.max_acceleration_ratio)
     << ", \"max_yaw_rate_ratio\": " << jnum(a.max_yaw_rate_ratio)
     << ", \"max_joint_rate_ratio\": " << jnum(a.max_joint_rate_ratio)
     << ", \"joint_limit_excess\": " << jnum(a.max_joint_limit_excess) << ", \"start_error\": " << jnum(a.start_error)
     << ", \"end_rate\": " << jnum(a.end_rate) << ", \"ee_position_error_m\": " << jnum(a.ee_position_error)
     << ", \"ee_direction_error_deg\": " << jnum(a.ee_direction_error_deg)
     << ", \"ee_direction_range_excess\": " << jnum(a.ee_direction_range_excess)
     << ", \"boxes_checked\": " << a.boxes_checked << ", \"voxels_checked\": " << (a.voxels_checked ? "true" : "false")
     << ", \"box_collisions\": " << a.box_collisions << ", \"voxel_collisions\": " << a.voxel_collisions
     << ", \"min_box_separation_m\": " << jnum(a.min_box_separation_m)
     << ", \"min_voxel_separation_m\": " << jnum(a.min_voxel_separation_m) << "}";
  return js.str();
}

struct Options {
  std::string scenario_file, csv_file, envelope_arg, geometry_file;
  double dt{0.01};
  int snapshots{6};
  int repeat{1};
  double max_time{0.0};  // 0: the scenario's caps
  bool diagnostics{false};
  std::string urdf_file, base_link{"base_link"}, tip_link{"end_effector"};  // --urdf: the arm from a URDF
};

/// Fills `o` from the command line; returns the exit code when the program should stop here
/// (bad arguments: 2, --help: 0).
std::optional<int> parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(std::string("missing value after ") + name);
      return argv[++i];
    };
    try {
      if (a == "--scenario") o->scenario_file = next("--scenario");
      else if (a == "--envelope") o->envelope_arg = next("--envelope");
      else if (a == "--csv") o->csv_file = next("--csv");
      else if (a == "--geometry") o->geometry_file = next("--geometry");
      else if (a == "--diagnostics") o->diagnostics = true;
      else if (a == "--urdf") o->urdf_file = next("--urdf");
      else if (a == "--base-link") o->base_link = next("--base-link");
      else if (a == "--tip-link") o->tip_link = next("--tip-link");
      else if (a == "--snapshots") {
        const std::string v = next("--snapshots");
        o->snapshots = std::stoi(v);
        if (o->snapshots < 1 || o->snapshots > 1000) return usage("--snapshots must be in 1..1000 (got " + v + ")");
      } else if (a == "--dt") {
        const std::string v = next("--dt");
        o->dt = std::stod(v);
        if (!(o->dt > 0.0)) return usage("--dt must be > 0 (got " + v + ")");
      } else if (a == "--repeat") {
        const std::string v = next("--repeat");
        o->repeat = std::stoi(v);
        if (o->repeat < 1) return usage("--repeat must be >= 1 (got " + v + ")");
      } else if (a == "--max-time") {
        const std::string v = next("--max-time");
        o->max_time = std::stod(v);
        if (!(o->max_time > 0.0) || !std::isfinite(o->max_time))
          return usage("--max-time must be > 0 s (got " + v + ")");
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
  if (o->scenario_file.empty()) return usage("--scenario is required");
  return std::nullopt;
}

/// --urdf: the arm from the URDF's chain (throws with the reason); none without --urdf.
std::optional<ArmChain> urdfArm(const Options& o) {
  if (o.urdf_file.empty()) return std::nullopt;
  const io::UrdfChainResult chain = io::armChainFromUrdfFile(o.urdf_file, o.base_link, o.tip_link);
  if (!chain.ok()) throw std::runtime_error("--urdf " + o.urdf_file + ": " + chain.error);
  return chain.chain;
}

/// The scenario with the command line's overrides, and its map; false (said on stderr and as
/// an invalid_input JSON object on stdout) when either cannot be read.
bool loadInputs(const Options& o, io::Scenario* sc, std::unique_ptr<am_mapping::OccupancyMap>* map) {
  try {
    *sc = io::loadScenario(o.scenario_file, urdfArm(o));
    if (!o.envelope_arg.empty()) sc->planner.envelope = io::parseEnvelope(o.envelope_arg, "command line", "--envelope");
    if (o.max_time > 0.0) {
      sc->planner.max_solve_time_s = o.max_time;
      sc->planner.corridor.jps_time_limit_s = o.max_time;
    }
    *map = am_mapping::OccupancyMap::fromSpec(sc->map);
  } catch (const std::exception& e) {
    std::cerr << "am_plan: " << e.what() << "\n";
    std::cout << "{\"status\": \"invalid_input\", \"reason\": " << jstr(e.what()) << "}\n";
    return false;
  }
  return true;
}

/// The printed result: status, figures of the last run, median timings over the runs, the
/// independent 1 ms audit of a success and the planner's own audit.
std::string resultJson(const io::Scenario& sc, const am_mapping::OccupancyMap& map, const tools::Measured& m) {
  const PlanResult& res = m.res;
  const PlanStats& st = res.stats;
  std::ostringstream js;
  js << "{\"scenario\": " << jstr(sc.name) << ", \"envelope\": "
     << jstr(envelopeName(sc.planner.envelope)) << ", \"status\": "
     << jstr(toString(res.status)) << ", \"status_code\": " << static_cast<int>(res.status)
     << ", \"reason\": " << jstr(res.reason);
  js << ", \"arrival_time_s\": " << jnum(res.ok() ? st.arrival_time_s : NAN)
     << ", \"path_length_m\": " << jnum(res.ok() ? st.path_length_m : NAN);
  js << ", \"time_ms\": {\"corridor\": " << jnum(median(m.corridor_ms)) << ", \"nlp\": " << jnum(median(m.nlp_ms))
     << ", \"total\": " << jnum(median(m.total_ms)) << ", \"audit\": " << jnum(median(m.audit_ms))
     << "}, \"repeat\": " << m.total_ms.size();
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
    // Independent audit at 1 ms: limits, start/end states, hull against the boxes themselves
    // and against the occupied voxels (not where the boxes are the map's whole geometry: their
    // voxels are only its conservative picture, issue 19).
    AuditGeometry geo;
    geo.boxes = sc.map.boxes;
    geo.map = map.exactGeometry() ? nullptr : &map;
    js << ", \"audit\": " << auditJson(auditTrajectory(sc.robot, sc.planner.limits, sc.request, res.trajectory, geo, 1e-3));
  } else {
    js << ", \"ee_final\": null";
  }
  // The planner's own audit, which gated the success (10 ms), and its repairs.
  js << ", \"plan_audit\": " << (st.audit.samples > 0 ? auditJson(st.audit) : std::string("null"))
     << ", \"audit_repairs\": " << st.audit_repairs << ", \"windows\": " << st.windows
     << ", \"window_refit\": " << (st.window_refit ? "true" : "false")
     << ", \"corridor_regrown\": " << (st.corridor_regrown ? "true" : "false");
  js << "}";
  return js.str();
}

/// The --csv file: the trajectory sampled every `dt` from 0 to T inclusive.
void writeCsv(std::ofstream& f, const io::Scenario& sc, const PlanResult& res, double dt) {
  // theta_i: the i-th movable joint of the chain, exactly as the URDF defines its position.
  const int dof = sc.robot.dof();
  f << "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate";
  for (int i = 1; i <= dof; ++i) f << ",theta" << i;
  for (int i = 1; i <= dof; ++i) f << ",theta" << i << "_rate";
  f << ",ee_x,ee_y,ee_z,ee_dx,ee_dy,ee_dz\n";
  const double T = res.trajectory.duration();
  const int steps = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  char buf[64];
  const auto put = [&](const char* format, double v) {
    std::snprintf(buf, sizeof buf, format, v);
    f << buf;
  };
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(T, k * dt);
    const CoupledState s = res.trajectory.sample(sc.robot, t);
    put("%.6f", t);
    for (const Eigen::Vector3d& v : {s.position, s.velocity, s.acceleration})
      for (int d = 0; d < 3; ++d) put(",%.9f", v(d));
    put(",%.9f", s.yaw);
    put(",%.9f", s.yaw_rate);
    for (int i = 0; i < dof; ++i) put(",%.9f", s.joints(i));
    for (int i = 0; i < dof; ++i) put(",%.9f", s.joint_rates(i));
    for (const Eigen::Vector3d& v : {s.ee_position, s.ee_direction})
      for (int d = 0; d < 3; ++d) put(",%.9f", v(d));
    f << "\n";
  }
}

/// The --csv (of a success) and --geometry files; false (said on stderr) when one cannot be written.
bool writeFiles(const Options& o, const io::Scenario& sc, const PlanResult& res) {
  if (res.ok() && !o.csv_file.empty()) {
    std::ofstream f(o.csv_file);
    if (!f) {
      std::cerr << "am_plan: cannot write --csv file '" << o.csv_file << "'\n";
      return false;
    }
    writeCsv(f, sc, res, o.dt);
  }
  if (!o.geometry_file.empty()) {
    std::ofstream f(o.geometry_file);
    if (!f) {
      std::cerr << "am_plan: cannot write --geometry file '" << o.geometry_file << "'\n";
      return false;
    }
    f << geometryJson(sc, res, o.snapshots) << "\n";
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const std::optional<int> stop = parseOptions(argc, argv, &o)) return *stop;
  io::Scenario sc;
  std::unique_ptr<am_mapping::OccupancyMap> map;
  if (!loadInputs(o, &sc, &map)) return 2;

  CoupledPlanner planner(sc.robot, sc.planner);
  if (o.diagnostics) planner.setDiagnostics([](const std::string& line) { std::cerr << "[planner] " << line << "\n"; });
  const tools::Measured m = tools::measure(planner, sc.request, *map, o.repeat);
  std::cout << resultJson(sc, *map, m) << std::endl;
  if (!writeFiles(o, sc, m.res)) return 2;
  const PlanResult& res = m.res;
  if (res.ok()) return 0;
  return res.status == PlanStatus::kInvalidRequest ? 2 : 1;
}
