// Parameters of the planning nodelet, read in one place with the fail-fast ParamLoader.
// ROS side only (never included by a core library).
#pragma once

#include <ros/node_handle.h>

#include <array>
#include <string>
#include <vector>

#include "am_planning/model/robot_model.h"
#include "am_planning/online/receding_horizon.h"
#include "am_planning/planner/planner.h"

namespace am_planning::ros_adapter {

using Rgba = std::array<float, 4>;  ///< r, g, b, a in [0, 1]

/// Colours and sampling of the visualisation (documented in config/planning.yaml).
struct VisualizationConfig {
  int path_samples{300};      ///< points along the multirotor and end-effector paths
  int hull_instants{7};       ///< instants at which the robot polyhedron is drawn (incl. 0 and T)
  double robot_rate{10.0};    ///< Hz, live robot markers from the measured state
  double line_width{0.03};    ///< m
  Rgba trajectory_color{1.0f, 0.7f, 0.4f, 1.0f};   ///< multirotor path
  Rgba ee_path_color{1.0f, 0.9f, 0.0f, 1.0f};      ///< end-effector path
  Rgba hull_color{0.3f, 0.45f, 1.0f, 0.25f};       ///< robot polyhedron faces (edges opaque)
  Rgba corridor_color{0.55f, 1.0f, 0.85f, 1.0f};   ///< corridor edges (faces at corridor_face_alpha)
  double corridor_face_alpha{0.08};
  Rgba arm_color{0.9f, 0.9f, 0.9f, 1.0f};          ///< arm at start and goal
  Rgba robot_color{0.85f, 0.2f, 0.6f, 1.0f};       ///< live robot
  Rgba optimistic_color{0.55f, 0.6f, 1.0f, 0.7f};  ///< with a sensor: the optimistic part of a plan (never flown)
};

/// With a sensor (issue 18): receding-horizon plans that commit only to observed free space
/// (planning.yaml `online/`; every key required when enabled).
struct OnlineConfig {
  bool enabled{false};  ///< true with sensing: the map starts unknown and grows in flight
  RecedingHorizonConfig horizon;  ///< replan_period_s, lead_time_s, stall_timeout_s, commit ... (s, m)
  /// am_msgs/SensorStatus of the mapping nodelet ("" = not watched): TIMEOUT ends a goal
  /// (SENSOR_TIMEOUT) after the committed part is flown.
  std::string sensor_status_topic{"/mapping/sensor_status"};
};

struct PlanningConfig {
  std::string frame_id{"map"};
  std::string shared_map_name{"am_map"};
  std::string odom_topic{"/mavros/local_position/odom"};
  std::string joint_state_topic{"/dynamixel_workbench/joint_states"};
  /// std_msgs/UInt32 of the bridge: the plan it flies (BridgeNodelet ~active_plan); a replan
  /// starts from a reference only while the bridge reports that plan. Empty: not checked.
  std::string bridge_plan_topic{"/bridge/active_plan"};
  /// am_msgs/Envelope, the bridge's live envelope: plans keep to the tighter of limits/ and it
  /// (live tuning, issue 21); empty: limits/ only.
  std::string bridge_envelope_topic{"/bridge/envelope"};
  std::vector<std::string> joint_names{"joint1", "joint2"};  ///< arm joints, as the servos name them
  double state_timeout{0.5};        ///< s; older odometry / joint states count as missing
  double replan_lead_time{0.4};     ///< s; a new trajectory starts this long after its solve begins
  double late_tolerance{0.1};       ///< s; a replan in flight finished later than its start + this is rejected
  double reference_tolerance{1.0};  ///< m; replan from the reference only while the robot is this close to it
  DirectionMode ee_goal_direction{DirectionMode::kFixed};  ///< how ~ee_goal (PoseStamped) is read
  int max_queued_goals{8};
  RobotConfig robot;
  PlannerConfig planner;
  VisualizationConfig viz;
  OnlineConfig online;
};

/// Reads every parameter of the private node handle `pnh`; throws std::invalid_argument
/// (after a FATAL log naming each bad parameter) when one is missing, mistyped or invalid.
PlanningConfig loadPlanningConfig(const ros::NodeHandle& pnh, const std::string& owner);

}  // namespace am_planning::ros_adapter
