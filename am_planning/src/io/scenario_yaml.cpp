#include "am_planning/io/scenario_yaml.h"

#include <algorithm>
#include <cmath>

#include "am_mapping/io/map_spec_yaml.h"
#include "yaml_helpers.h"

namespace am_planning::io {

using namespace detail;

Envelope parseEnvelope(const std::string& text, const std::string& where, const std::string& key) {
  if (text == "polyhedron") return Envelope::kPolyhedron;
  if (text == "sphere") return Envelope::kSphere;
  fail(where, key, "value '" + text + "' is not one of polyhedron, sphere");
}

namespace {

void parsePlanner(const YAML::Node& node, const std::string& where, PlannerConfig* p) {
  rejectUnknownKeys(node,
                    {"envelope", "sphere_radius", "safety_margin", "position_degree", "yaw_degree", "joint_degree",
                     "max_iterations", "max_solve_time_s", "max_extra_segments", "window_segments", "window_commit",
                     "corridor"},
                    where, "planner");
  if (node["envelope"]) p->envelope = parseEnvelope(node["envelope"].Scalar(), where, "planner.envelope");
  if (node["sphere_radius"]) p->sphere_radius = number(node["sphere_radius"], where, "planner.sphere_radius");
  if (node["safety_margin"]) p->safety_margin = number(node["safety_margin"], where, "planner.safety_margin");
  if (node["position_degree"]) p->position_degree = integer(node["position_degree"], where, "planner.position_degree");
  if (node["yaw_degree"]) p->yaw_degree = integer(node["yaw_degree"], where, "planner.yaw_degree");
  if (node["joint_degree"]) p->joint_degree = integer(node["joint_degree"], where, "planner.joint_degree");
  if (node["max_iterations"]) p->max_iterations = integer(node["max_iterations"], where, "planner.max_iterations");
  if (node["max_solve_time_s"]) p->max_solve_time_s = number(node["max_solve_time_s"], where, "planner.max_solve_time_s");
  if (node["max_extra_segments"])
    p->max_extra_segments = integer(node["max_extra_segments"], where, "planner.max_extra_segments");
  if (node["window_segments"]) p->window_segments = integer(node["window_segments"], where, "planner.window_segments");
  if (node["window_commit"]) p->window_commit = integer(node["window_commit"], where, "planner.window_commit");
  if (node["corridor"]) {
    const YAML::Node c = node["corridor"];
    rejectUnknownKeys(c, {"method", "inflation_radius", "local_box_half_size", "shrink_distance", "ompl_time_limit_s"},
                      where, "planner.corridor");
    if (c["method"]) {
      const std::string m = c["method"].Scalar();
      if (m == "jps") p->corridor.method = am_mapping::SearchMethod::kJps;
      else if (m == "rrt_connect") p->corridor.method = am_mapping::SearchMethod::kOmplRrtConnect;
      else if (m == "informed_rrt_star") p->corridor.method = am_mapping::SearchMethod::kOmplInformedRrtStar;
      else fail(where, "planner.corridor.method", "value '" + m + "' is not one of jps, rrt_connect, informed_rrt_star");
    }
    if (c["inflation_radius"]) p->corridor.inflation_radius = number(c["inflation_radius"], where, "planner.corridor.inflation_radius");
    if (c["local_box_half_size"])
      p->corridor.local_box_half_size = number(c["local_box_half_size"], where, "planner.corridor.local_box_half_size");
    if (c["shrink_distance"]) p->corridor.shrink_distance = number(c["shrink_distance"], where, "planner.corridor.shrink_distance");
    if (c["ompl_time_limit_s"])
      p->corridor.ompl_time_limit_s = number(c["ompl_time_limit_s"], where, "planner.corridor.ompl_time_limit_s");
  }
}

void parseStart(const YAML::Node& s, const std::string& where, const RobotConfig& robot, StartState* st) {
  rejectUnknownKeys(s, {"position", "yaw", "joints", "velocity", "acceleration", "yaw_rate", "joint_rates"}, where, "start");
  st->position = vec(s["position"], 3, where, "start.position");
  st->yaw = number(s["yaw"], where, "start.yaw");
  const int dof = robot.dof();
  st->joints = vec(s["joints"], dof, where, "start.joints");
  st->joint_rates = JointVector::Zero(dof);
  if (s["velocity"]) st->velocity = vec(s["velocity"], 3, where, "start.velocity");
  if (s["acceleration"]) st->acceleration = vec(s["acceleration"], 3, where, "start.acceleration");
  if (s["yaw_rate"]) st->yaw_rate = number(s["yaw_rate"], where, "start.yaw_rate");
  if (s["joint_rates"]) st->joint_rates = vec(s["joint_rates"], dof, where, "start.joint_rates");
  for (int d = 0; d < dof; ++d)
    if (st->joints(d) < robot.arm.joints[static_cast<size_t>(d)].lower ||
        st->joints(d) > robot.arm.joints[static_cast<size_t>(d)].upper)
      fail(where, "start.joints[" + std::to_string(d) + "]",
           "value " + std::to_string(st->joints(d)) + " is outside the joint limits");
}

void parseGoal(const YAML::Node& g, const std::string& where, EeGoal* goal) {
  rejectUnknownKeys(g, {"ee_position", "ee_direction", "ee_direction_range"}, where, "goal");
  goal->position = vec(g["ee_position"], 3, where, "goal.ee_position");
  if (g["ee_direction"] && g["ee_direction_range"])
    fail(where, "goal.ee_direction_range", "cannot be given together with goal.ee_direction");
  if (g["ee_direction"]) {
    const Eigen::Vector3d a = vec(g["ee_direction"], 3, where, "goal.ee_direction");
    if (!(a.norm() > 1e-9)) fail(where, "goal.ee_direction", "value " + show(g["ee_direction"]) + " has zero length");
    if (std::abs(a.norm() - 1.0) > 1e-3)
      fail(where, "goal.ee_direction", "value " + show(g["ee_direction"]) + " is not a unit vector");
    goal->mode = DirectionMode::kFixed;
    goal->direction = a.normalized();
  } else if (g["ee_direction_range"]) {
    const YAML::Node r = g["ee_direction_range"];
    rejectUnknownKeys(r, {"min", "max"}, where, "goal.ee_direction_range");
    goal->mode = DirectionMode::kRange;
    goal->direction_min = vec(r["min"], 3, where, "goal.ee_direction_range.min");
    goal->direction_max = vec(r["max"], 3, where, "goal.ee_direction_range.max");
    for (int c = 0; c < 3; ++c)
      if (goal->direction_min(c) > goal->direction_max(c))
        fail(where, "goal.ee_direction_range.min[" + std::to_string(c) + "]",
             "value " + std::to_string(goal->direction_min(c)) + " exceeds max " + std::to_string(goal->direction_max(c)));
  }
}

void parseLimits(const YAML::Node& l, const std::string& where, int dof, DynamicLimits* limits) {
  rejectUnknownKeys(l, {"v_max", "a_max", "yaw_rate_max", "joint_rate_max"}, where, "limits");
  if (l["v_max"]) limits->v_max = vec(l["v_max"], 3, where, "limits.v_max");
  if (l["a_max"]) limits->a_max = vec(l["a_max"], 3, where, "limits.a_max");
  if (l["yaw_rate_max"]) limits->yaw_rate_max = number(l["yaw_rate_max"], where, "limits.yaw_rate_max");
  if (l["joint_rate_max"]) limits->joint_rate_max = vec(l["joint_rate_max"], dof, where, "limits.joint_rate_max");
}

/// limits.joint_rate_max for the arm: the default holds only for the default's 2 joints; each
/// entry is capped by the chain's velocity limit (a URDF's; often a placeholder like 10000).
void checkJointRates(const YAML::Node& root, const std::string& where, const ArmChain& arm, DynamicLimits* limits) {
  if (limits->joint_rate_max.size() != arm.dof())
    fail(where, "limits.joint_rate_max",
         (root["limits"] && root["limits"]["joint_rate_max"] ? std::string("has ") : std::string("is required: the default has ")) +
             std::to_string(limits->joint_rate_max.size()) + " entries and the arm " + std::to_string(arm.dof()) + " joints");
  arm.capRates(&limits->joint_rate_max);
}

}  // namespace

Scenario loadScenario(const std::string& file, const std::optional<ArmChain>& arm) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": cannot read: " + e.what());
  }
  const std::string& where = file;
  rejectUnknownKeys(root, {"name", "map", "start", "goal", "limits", "weights", "robot", "planner"}, where, "");
  const auto slash = file.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : file.substr(0, slash);
  Scenario sc;
  sc.file = file;
  sc.name = root["name"] ? root["name"].Scalar() : file;
  if (!root["map"]) fail(where, "map", "is required");
  sc.map = am_mapping::io::parseMapSpec(root["map"], where, base_dir);
  if (root["robot"]) {
    const std::string rf = root["robot"].Scalar();
    sc.robot = loadRobotConfig(!rf.empty() && rf[0] == '/' ? rf : base_dir + "/" + rf);
  }
  if (arm) {
    sc.robot.arm = *arm;
    const std::string bad = sc.robot.validate();
    if (!bad.empty()) throw ConfigError(where + ": the arm: " + bad);
  }
  if (!root["start"]) fail(where, "start", "is required");
  parseStart(root["start"], where, sc.robot, &sc.request.start);
  if (!root["goal"]) fail(where, "goal", "is required");
  parseGoal(root["goal"], where, &sc.request.goal);
  // limits and weights
  PlannerConfig& pc = sc.planner;
  if (root["limits"]) parseLimits(root["limits"], where, sc.robot.dof(), &pc.limits);
  checkJointRates(root, where, sc.robot.arm, &pc.limits);
  if (root["weights"]) {
    const Eigen::VectorXd w = vec(root["weights"], 4, where, "weights");
    pc.weights = {w(0), w(1), w(2), w(3)};
  }
  if (root["planner"]) parsePlanner(root["planner"], where, &pc);
  const std::string why = pc.validate();
  if (!why.empty()) throw ConfigError(where + ": " + why);
  return sc;
}

}  // namespace am_planning::io
