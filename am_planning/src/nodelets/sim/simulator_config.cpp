// Fills SimulatorNodeConfig from the parameter server, fail-fast.
#include "am_planning/nodelets/sim/simulator_config.h"

#include <ros/param.h>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/ros/robot_params.h"

namespace am_planning::ros_adapter {

using am_mapping::ros_util::ParamLoader;

SimulatorNodeConfig loadSimulatorConfig(const ros::NodeHandle& nh, const std::string& owner) {
  SimulatorNodeConfig c;
  ParamLoader p(nh, owner);
  p.optional("frame_id", c.frame_id);
  p.optional("frames/base", c.base_frame);
  p.optional("topics/setpoint_raw", c.setpoint_raw_topic);
  p.optional("topics/setpoint_position", c.setpoint_position_topic);
  p.optional("topics/joint_trajectory", c.joint_trajectory_topic);
  p.optional("topics/odometry", c.odom_topic);
  p.optional("topics/pose", c.pose_topic);
  p.optional("topics/state", c.state_topic);
  p.optional("topics/joint_states", c.joint_state_topic);
  p.optional("physics_rate_hz", c.physics_rate_hz);
  p.optional("output_rate_hz", c.output_rate_hz);
  p.optional("state_rate_hz", c.state_rate_hz);
  p.positive("physics_rate_hz", c.physics_rate_hz);
  p.positive("output_rate_hz", c.output_rate_hz);
  p.positive("state_rate_hz", c.state_rate_hz);
  if (c.output_rate_hz > c.physics_rate_hz) p.reject(nh.resolveName("output_rate_hz") + " must be <= physics_rate_hz");
  p.optional("clock/time_scale", c.time_scale);
  if (!(c.time_scale >= 0.0 && c.time_scale <= 50.0))
    p.reject(nh.resolveName("clock/time_scale") + " must be in [0, 50], is " + std::to_string(c.time_scale));
  p.optional("clock/max_setpoint_lead_s", c.max_setpoint_lead_s);
  p.positive("clock/max_setpoint_lead_s", c.max_setpoint_lead_s);
  bool sim_time = false;
  if (c.time_scale > 0.0 && !(ros::param::get("/use_sim_time", sim_time) && sim_time))
    p.reject(nh.resolveName("clock/time_scale") + " > 0 drives /clock: it needs /use_sim_time true");
  SimulatorConfig& s = c.sim;
  loadRobotConfig(p, s.robot);
  loadJointNames(p, nh, s.robot.dof(), c.joint_names);
  p.fixedVector<3>("initial/position", s.initial_position, false);
  p.optional("initial/yaw", s.initial_yaw);
  loadJointVector(p, nh, "initial/joints", s.robot.dof(), s.initial_joints, false);
  p.optional("dynamics/integration_step_s", s.physics_dt);
  p.optional("dynamics/command_latency_s", s.command_latency_s);
  p.optional("dynamics/drag", s.drag);
  p.optional("dynamics/attitude_time_constant_s", s.attitude_time_constant);
  p.optional("dynamics/thrust_time_constant_s", s.thrust_time_constant);
  p.optional("dynamics/max_tilt", s.max_tilt);
  p.optional("dynamics/max_thrust_to_weight", s.max_thrust_to_weight);
  p.optional("controller/pos_gain", s.pos_gain);
  p.optional("controller/vel_gain", s.vel_gain);
  p.optional("controller/vel_integral_gain", s.vel_integral_gain);
  p.optional("controller/max_velocity", s.max_velocity);
  p.optional("controller/yaw_gain", s.yaw_gain);
  p.optional("controller/yaw_time_constant_s", s.yaw_time_constant);
  p.optional("controller/max_yaw_rate", s.max_yaw_rate);
  p.optional("offboard/min_rate_hz", s.offboard_min_rate_hz);
  p.optional("offboard/window_s", s.offboard_window_s);
  p.optional("servos/gain", s.servo_gain);
  loadJointVector(p, nh, "servos/max_rate", s.robot.dof(), s.servo_max_rate, false);
  p.optional("servos/drop_while_moving", s.servo_drop_while_moving);
  const std::string why = s.validate();
  if (!why.empty()) p.reject(nh.resolveName("") + ": " + why);
  p.finish();
  return c;
}

}  // namespace am_planning::ros_adapter
