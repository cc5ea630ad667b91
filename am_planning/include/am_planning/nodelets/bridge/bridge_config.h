// Parameters of the bridge nodelet, read in one place with the fail-fast ParamLoader
// (documented, with units, in config/bridge.yaml; the robot/ sub-namespace is config/robot.yaml).
// ROS side only (never included by a core library).
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "am_planning/execution/setpoint_sampler.h"

namespace am_planning::ros_adapter {


enum class SetpointMode { kRaw = 0, kPosition = 1 };  ///< setpoint_raw/local or setpoint_position/local

struct BridgeConfig {
  std::string frame_id{"map"};  ///< frame of the trajectories and setpoints
  double rate_hz{50.0};         ///< Hz, setpoint stream rate (PX4 needs > 2 Hz)
  SetpointMode setpoint_mode{SetpointMode::kRaw};
  std::string odom_topic{"/mavros/local_position/odom"};
  std::string joint_state_topic{"/dynamixel_workbench/joint_states"};
  std::string state_topic{"/mavros/state"};
  bool gate_on_offboard{true};  ///< use the FCU mode: outside OFFBOARD hold follows odometry
  std::string setpoint_raw_topic{"/mavros/setpoint_raw/local"};
  std::string setpoint_position_topic{"/mavros/setpoint_position/local"};
  std::string joint_trajectory_topic{"/dynamixel_workbench/joint_trajectory"};
  std::vector<std::string> joint_names{"joint1", "joint2"};
  int arm_points{2};          ///< points per streamed joint trajectory
  double arm_point_dt{0.0};   ///< s between those points; 0 = 0.75 stream period
  double status_rate_hz{2.0}; ///< Hz, ~status is also published on every change
  SamplerConfig sampler;      ///< tolerances; joint limits from robot/
};

/// Throw std::invalid_argument (after a FATAL log naming every bad parameter) on a missing,
/// mistyped or invalid parameter.
BridgeConfig loadBridgeConfig(const ros::NodeHandle& pnh, const std::string& owner);

}  // namespace am_planning::ros_adapter
