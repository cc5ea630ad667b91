// Fills PlanningConfig from the parameter server: robot/ (config/robot.yaml) and the
// planner, state and visualisation keys of config/planning.yaml. Fail-fast: every problem is
// collected and reported at once.
#include "am_planning/nodelets/planning/planning_config.h"

#include <cmath>
#include <sstream>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/ros/robot_params.h"
#include "am_planning/ros/sensor_params.h"

namespace am_planning::ros_adapter {
namespace {

using am_mapping::ros_util::ParamLoader;

std::string resolved(const ros::NodeHandle& nh, const std::string& name) { return nh.resolveName(name); }

void colour(ParamLoader& p, const ros::NodeHandle& nh, const std::string& name, Rgba& out) {
  if (!nh.hasParam(name)) return;
  std::vector<double> v;
  if (!nh.getParam(name, v) || (v.size() != 3 && v.size() != 4)) {
    p.reject(resolved(nh, name) + " must be [r, g, b] or [r, g, b, a] with values in [0, 1]");
    return;
  }
  for (double c : v)
    if (!(c >= 0.0 && c <= 1.0)) {
      p.reject(resolved(nh, name) + " has a component outside [0, 1]");
      return;
    }
  for (size_t i = 0; i < v.size(); ++i) out[i] = static_cast<float>(v[i]);
}

/// A string parameter that must be one of `choices`; returns the index of the choice.
int choice(ParamLoader& p, const ros::NodeHandle& nh, const std::string& name, const std::vector<std::string>& choices,
           int current, bool is_required) {
  std::string value;
  if (is_required)
    p.required(name, value);
  else
    p.optional(name, value);
  if (value.empty()) return current;
  for (size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == value) return static_cast<int>(i);
  std::ostringstream why;
  why << resolved(nh, name) << " is '" << value << "', expected one of:";
  for (const auto& c : choices) why << " " << c;
  p.reject(why.str());
  return current;
}

void loadPlanner(ParamLoader& p, const ros::NodeHandle& nh, const RobotConfig& robot, PlannerConfig& c) {
  p.fixedVector<3>("limits/v_max", c.limits.v_max, true);
  p.fixedVector<3>("limits/a_max", c.limits.a_max, true);
  p.required("limits/yaw_rate_max", c.limits.yaw_rate_max);
  loadJointVector(p, nh, "limits/joint_rate_max", robot.dof(), c.limits.joint_rate_max, true);
  robot.arm.capRates(&c.limits.joint_rate_max);
  p.required("weights/jerk", c.weights.jerk);
  p.required("weights/yaw_rate", c.weights.yaw_rate);
  p.required("weights/joint_rate", c.weights.joint_rate);
  p.required("weights/time", c.weights.time);
  c.envelope = static_cast<Envelope>(
      choice(p, nh, "envelope", {"polyhedron", "sphere"}, static_cast<int>(c.envelope), true));
  p.optional("sphere_radius", c.sphere_radius);
  p.optional("safety_margin", c.safety_margin);
  p.optional("position_degree", c.position_degree);
  p.optional("yaw_degree", c.yaw_degree);
  p.optional("joint_degree", c.joint_degree);
  p.optional("max_iterations", c.max_iterations);
  p.optional("max_solve_time_s", c.max_solve_time_s);
  p.optional("max_extra_segments", c.max_extra_segments);
  p.optional("window_segments", c.window_segments);
  p.optional("window_commit", c.window_commit);
  auto& k = c.corridor;
  k.method = static_cast<am_mapping::SearchMethod>(choice(
      p, nh, "corridor/method", {"jps", "rrt_connect", "informed_rrt_star"}, static_cast<int>(k.method), false));
  p.optional("corridor/inflation_radius", k.inflation_radius);
  p.optional("corridor/local_box_half_size", k.local_box_half_size);
  p.optional("corridor/shrink_distance", k.shrink_distance);
  p.optional("corridor/ompl_time_limit_s", k.ompl_time_limit_s);
  p.optional("corridor/jps_time_limit_s", k.jps_time_limit_s);
  p.optional("corridor/jps_coarse_factor", k.jps_coarse_factor);
  p.optional("corridor/jps_jump_tables", k.jps_jump_tables);
  const std::string why = c.validate();
  if (!why.empty()) p.reject(resolved(nh, "") + " planner parameters: " + why);
}

void loadVisualization(ParamLoader& p, const ros::NodeHandle& nh, VisualizationConfig& v) {
  p.optional("visualization/path_samples", v.path_samples);
  p.optional("visualization/hull_instants", v.hull_instants);
  p.optional("visualization/robot_rate", v.robot_rate);
  p.optional("visualization/line_width", v.line_width);
  p.optional("visualization/corridor_face_alpha", v.corridor_face_alpha);
  colour(p, nh, "visualization/trajectory_color", v.trajectory_color);
  colour(p, nh, "visualization/ee_path_color", v.ee_path_color);
  colour(p, nh, "visualization/hull_color", v.hull_color);
  colour(p, nh, "visualization/corridor_color", v.corridor_color);
  colour(p, nh, "visualization/arm_color", v.arm_color);
  colour(p, nh, "visualization/robot_color", v.robot_color);
  colour(p, nh, "visualization/optimistic_color", v.optimistic_color);
  if (v.path_samples < 2) p.reject(resolved(nh, "visualization/path_samples") + " must be >= 2");
  if (v.hull_instants < 2) p.reject(resolved(nh, "visualization/hull_instants") + " must be >= 2");
  p.positive("visualization/robot_rate", v.robot_rate);
  p.positive("visualization/line_width", v.line_width);
  if (!(v.corridor_face_alpha >= 0.0 && v.corridor_face_alpha <= 1.0))
    p.reject(resolved(nh, "visualization/corridor_face_alpha") + " must be in [0, 1]");
}

/// online/sensor/: config/sensor.yaml as the launch files load it, online/sensor/model (their
/// `sensing`) naming the section: the view the receding horizon turns to look with.
void loadSensorView(ParamLoader& p, const ros::NodeHandle& nh, SensorView& view) {
  std::string model;
  p.required("online/sensor/model", model);
  DepthSensorConfig sensor;
  if (!sensorKindFromName(model, &sensor.kind)) {
    p.reject(resolved(nh, "online/sensor/model") + " must be camera or lidar (got '" + model + "')");
    return;
  }
  sensor = sensor.kind == SensorKind::kCamera ? DepthSensorConfig::camera() : DepthSensorConfig::lidar();
  const std::string ns = "online/sensor/" + model;
  const Eigen::Isometry3d T_B_S = loadSensorMount(p, ns);
  loadSensorModel(p, ns, sensor);
  view = sensor.view(T_B_S);
}

void loadOnline(ParamLoader& p, const ros::NodeHandle& nh, OnlineConfig& o) {
  p.optional("online/enabled", o.enabled);
  if (!o.enabled) return;
  RecedingHorizonConfig& h = o.horizon;
  p.required("online/replan_period", h.replan_period_s);
  p.required("online/lead_time", h.lead_time_s);
  p.required("online/stall_timeout", h.stall_timeout_s);
  p.required("online/progress", h.progress_m);
  p.required("online/approach_timeout", h.approach_timeout_s);
  p.required("online/goal_occupied_confirmations", h.goal_occupied_confirmations);
  p.required("online/near_unknown_radius", h.near_unknown_radius_m);
  p.required("online/near_keep_goal", h.near_keep_goal_m);
  p.required("online/max_solve_time", h.max_solve_time_s);
  p.required("online/rest_max_solve_time", h.rest_max_solve_time_s);
  p.required("online/heading_weight", h.heading_weight);
  p.required("online/look_turns", h.look_turns);
  p.required("online/keep_route", h.keep_route_m);
  p.required("online/plan_margin", h.plan_margin_m);
  p.required("online/look_min_turn", h.look_min_turn_rad);
  loadSensorView(p, nh, h.view);
  p.required("online/look_view_margin", h.look_view_margin_rad);
  p.required("online/look_back_max", h.look_back_max_m);
  p.required("online/plan_keeps_commit_margin", h.plan_keeps_commit_margin);
  p.required("online/arrive_tolerance", h.arrive_tolerance_m);
  p.required("online/arrive_direction_tolerance", h.arrive_direction_tol_rad);
  p.required("online/commit_dt", h.commit.dt_s);
  p.required("online/commit_margin", h.commit.margin_m);
  p.required("online/commit_escape", h.commit.escape_s);
  p.required("online/commit_step", h.commit.step_s);
  p.required("online/sensor_status_topic", o.sensor_status_topic);
  const std::string why = h.validate();
  if (!why.empty()) p.reject(resolved(nh, "online") + ": " + why);
}

}  // namespace

PlanningConfig loadPlanningConfig(const ros::NodeHandle& nh, const std::string& owner) {
  PlanningConfig c;
  ParamLoader p(nh, owner);
  p.required("frame_id", c.frame_id);
  p.optional("shared_map_name", c.shared_map_name);
  p.optional("odom_topic", c.odom_topic);
  p.optional("joint_state_topic", c.joint_state_topic);
  p.optional("bridge_plan_topic", c.bridge_plan_topic);
  p.optional("bridge_envelope_topic", c.bridge_envelope_topic);
  p.optional("state_timeout", c.state_timeout);
  p.optional("replan_lead_time", c.replan_lead_time);
  p.optional("late_tolerance", c.late_tolerance);
  p.optional("reference_tolerance", c.reference_tolerance);
  p.optional("max_queued_goals", c.max_queued_goals);
  c.ee_goal_direction = choice(p, nh, "ee_goal_direction", {"none", "fixed"}, 1, false) == 0 ? DirectionMode::kNone
                                                                                            : DirectionMode::kFixed;
  if (c.frame_id.empty()) p.reject(resolved(nh, "frame_id") + " must not be empty");
  if (c.shared_map_name.empty()) p.reject(resolved(nh, "shared_map_name") + " must not be empty");
  p.positive("state_timeout", c.state_timeout);
  p.positive("replan_lead_time", c.replan_lead_time);
  p.positive("late_tolerance", c.late_tolerance, true);
  p.positive("reference_tolerance", c.reference_tolerance);
  if (c.max_queued_goals < 1) p.reject(resolved(nh, "max_queued_goals") + " must be >= 1");
  loadRobotConfig(p, c.robot);
  loadJointNames(p, nh, c.robot.dof(), c.joint_names);
  loadPlanner(p, nh, c.robot, c.planner);
  loadVisualization(p, nh, c.viz);
  loadOnline(p, nh, c.online);
  p.finish();
  return c;
}

}  // namespace am_planning::ros_adapter
