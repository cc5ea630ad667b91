// Fills BridgeConfig from the parameter server, fail-fast.
#include "am_planning/nodelets/bridge/bridge_config.h"

#include <ros/param.h>

#include <algorithm>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/ros/robot_params.h"

namespace am_planning::ros_adapter {

using am_mapping::ros_util::ParamLoader;


BridgeConfig loadBridgeConfig(const ros::NodeHandle& nh, const std::string& owner) {
  BridgeConfig c;
  ParamLoader p(nh, owner);
  p.optional("frame_id", c.frame_id);
  p.optional("rate_hz", c.rate_hz);
  if (!(c.rate_hz >= 10.0 && c.rate_hz <= 500.0))
    p.reject(nh.resolveName("rate_hz") + " must be in [10, 500] Hz (PX4 needs a steady stream above 2 Hz; got " +
             std::to_string(c.rate_hz) + ")");
  std::string mode = "raw";
  p.optional("setpoint_mode", mode);
  if (mode == "raw")
    c.setpoint_mode = SetpointMode::kRaw;
  else if (mode == "position")
    c.setpoint_mode = SetpointMode::kPosition;
  else
    p.reject(nh.resolveName("setpoint_mode") + " is '" + mode + "', expected raw or position");
  p.optional("topics/odometry", c.odom_topic);
  p.optional("topics/joint_states", c.joint_state_topic);
  p.optional("topics/state", c.state_topic);
  p.optional("gate_on_offboard", c.gate_on_offboard);
  p.optional("topics/setpoint_raw", c.setpoint_raw_topic);
  p.optional("topics/setpoint_position", c.setpoint_position_topic);
  p.optional("topics/joint_trajectory", c.joint_trajectory_topic);
  p.optional("arm_points", c.arm_points);
  if (c.arm_points < 1 || c.arm_points > 10) p.reject(nh.resolveName("arm_points") + " must be in [1, 10]");
  p.optional("arm_point_dt", c.arm_point_dt);
  if (!(c.arm_point_dt >= 0.0 && c.arm_point_dt <= 1.0)) p.reject(nh.resolveName("arm_point_dt") + " must be in [0, 1] s");
  p.optional("status_rate_hz", c.status_rate_hz);
  p.positive("status_rate_hz", c.status_rate_hz);
  p.optional("max_start_lag_s", c.sampler.max_start_lag_s);
  p.optional("odom_timeout_s", c.sampler.odom_timeout_s);
  p.optional("joint_state_timeout_s", c.sampler.joint_state_timeout_s);
  // The safety envelope: required, no silent defaults.
  TrajectoryGuardConfig& g = c.sampler.guard;
  p.fixedVector<3>("geofence_min", g.geofence_min, true);
  p.fixedVector<3>("geofence_max", g.geofence_max, true);
  p.fixedVector<3>("limits/v_max", g.v_max, true);
  p.fixedVector<3>("limits/a_max", g.a_max, true);
  p.required("limits/yaw_rate_max", g.yaw_rate_max);
  p.required("limits/tolerance", g.limit_tolerance);
  p.required("max_start_offset_m", g.max_start_offset_m);
  p.required("max_start_velocity_offset", g.max_start_velocity_offset);
  p.required("max_start_yaw_offset", g.max_start_yaw_offset);
  p.required("max_start_joint_offset", g.max_start_joint_offset);
  p.optional("joint_limit_tolerance", g.joint_limit_tolerance);
  p.optional("max_boundary_jump", g.max_boundary_jump);
  p.optional("check_dt", g.check_dt);
  p.optional("max_duration_s", g.max_duration_s);
  p.optional("max_segments", g.max_segments);
  p.optional("max_degree", g.max_degree);
  loadRobotConfig(p, g.robot);
  loadJointNames(p, nh, g.robot.dof(), c.joint_names);
  loadJointVector(p, nh, "limits/joint_rate_max", g.robot.dof(), g.joint_rate_max, true);
  // The URDF's velocity limit caps the envelope too (the servos' rating, when the URDF has it).
  g.robot.arm.capRates(&g.joint_rate_max);
  g.joint_min = g.robot.jointMin();
  g.joint_max = g.robot.jointMax();
  const std::string why = c.sampler.validate();
  if (!why.empty()) p.reject(nh.resolveName("") + " sampler: " + why);
  p.finish();
  return c;
}

}  // namespace am_planning::ros_adapter
