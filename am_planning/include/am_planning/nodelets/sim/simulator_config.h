// Parameters of the simulator nodelet, read in one place with the fail-fast ParamLoader
// (documented, with units, in config/simulator.yaml; the robot/ sub-namespace is config/robot.yaml).
// ROS side only (never included by a core library).
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "am_planning/sim/simulator.h"

namespace am_planning::ros_adapter {

struct SimulatorNodeConfig {
  std::string frame_id{"map"};
  std::string base_frame{"base_link"};  ///< TF frame_id -> base_frame; the arm frames come from robot_state_publisher
  std::string setpoint_raw_topic{"/mavros/setpoint_raw/local"};
  std::string setpoint_position_topic{"/mavros/setpoint_position/local"};
  std::string joint_trajectory_topic{"/dynamixel_workbench/joint_trajectory"};
  std::string odom_topic{"/mavros/local_position/odom"};
  std::string pose_topic{"/mavros/local_position/pose"};
  std::string state_topic{"/mavros/state"};
  std::string joint_state_topic{"/dynamixel_workbench/joint_states"};
  std::vector<std::string> joint_names{"joint1", "joint2"};
  double physics_rate_hz{100.0};  ///< Hz, integration timer (fixed steps of sim.physics_dt inside)
  double output_rate_hz{50.0};    ///< Hz, odometry / pose / joint states / TF
  double state_rate_hz{5.0};      ///< Hz, /mavros/state (also on every change)
  /// clock/time_scale: 0 (default) = physics on ROS time as it comes. > 0 (needs
  /// /use_sim_time true): the simulator drives /clock itself, one physics step of
  /// 1 / physics_rate_hz simulated seconds per tick, ticking time_scale times faster than that
  /// on the wall clock (a loaded machine slows simulated time down, never the physics).
  double time_scale{0.0};
  /// clock/max_setpoint_lead_s (with time_scale > 0): once setpoints have arrived, the clock
  /// runs at most this far (s, simulated) past the latest one, so a stalled setpoint stream
  /// (e.g. a busy machine) pauses simulated time instead of tripping the simulated failsafe;
  /// must exceed the bridge's stream period.
  double max_setpoint_lead_s{0.1};
  SimulatorConfig sim;            ///< robot/ + dynamics, initial pose
};

/// Throw std::invalid_argument (after a FATAL log naming every bad parameter) on a missing,
/// mistyped or invalid parameter.
SimulatorNodeConfig loadSimulatorConfig(const ros::NodeHandle& pnh, const std::string& owner);

}  // namespace am_planning::ros_adapter
