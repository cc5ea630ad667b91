// Message <-> core helpers of the planning nodelet: goals, measured state, the start state
// of a (re)plan, result messages. ROS side only.
#pragma once

#include <am_msgs/EeGoal.h>
#include <am_msgs/PlanResult.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <string>
#include <vector>

#include "am_planning/model/robot_model.h"
#include "am_planning/planner/planner.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning::ros_adapter {

/// Extra statuses of the ROS layer, beyond PlanStatus (= am_msgs/PlanResult constants).
constexpr uint8_t kStatusNoMap = am_msgs::PlanResult::NO_MAP;
constexpr uint8_t kStatusNoState = am_msgs::PlanResult::NO_STATE;

/// A goal as the planner takes it, plus the envelope the request chose.
struct GoalRequest {
  EeGoal goal;
  Envelope envelope{Envelope::kPolyhedron};
  std::string frame_id;  ///< frame of the goal as received
};

/// PoseStamped -> goal: position, and approach direction = the pose's x axis when `mode` is
/// kFixed. Returns false with the reason when the pose is not finite or its quaternion is zero.
bool goalFromPose(const geometry_msgs::PoseStamped& pose, DirectionMode mode, Envelope envelope, GoalRequest* out,
                  std::string* why);

/// am_msgs/EeGoal -> goal. Checks the mode and envelope constants, finiteness, a non-zero
/// fixed direction (normalised) and min <= max for a range.
bool goalFromMsg(const am_msgs::EeGoal& msg, GoalRequest* out, std::string* why);

/// A goal given in another frame, transformed into `frame` with TF (waits up to 0.5 s for the
/// transform); false (and *why) when there is none, or for a direction range that would rotate.
bool goalToFrame(const tf2_ros::Buffer& tf, const std::string& frame, GoalRequest* r, std::string* why);

/// The robot's measured state from odometry + joint states, world frame.
struct MeasuredState {
  bool has_odom{false};
  bool has_joints{false};
  ros::Time odom_stamp, joints_stamp;    ///< header stamps (receive time when the header has none)
  std::string odom_frame;
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};  ///< world frame (odometry twist is body frame)
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};
  JointVector joints;       ///< rad, one per arm joint (in joint_names' order)
  JointVector joint_rates;  ///< rad/s
};

/// Stores odometry into `state`: the twist is in the body (child) frame, so it is rotated into
/// the world frame with the pose's orientation (mavros' convention). False when not finite.
bool storeOdometry(const nav_msgs::Odometry& odom, const ros::Time& received, MeasuredState* state, std::string* why);

/// Stores the arm joints found by name (one per name, in that order); false (state untouched)
/// when a name is missing.
bool storeJointState(const sensor_msgs::JointState& js, const std::vector<std::string>& names,
                     const ros::Time& received, MeasuredState* state, std::string* why);

/// Yaw (rad) of a world-frame orientation (ENU, rotation about z first).
double yawOf(const Eigen::Quaterniond& q);

/// The trajectory being flown, with the time its tau = 0 is flown.
struct ActivePlan {
  CoupledTrajectory trajectory;
  ros::Time start;
  bool valid{false};
  uint32_t plan_id{0};
  uint32_t goal_id{0};  ///< the goal it flies to (0: none)
  ros::Time published;  ///< when it was sent to the bridge
  GoalRequest request;  ///< the goal it flies to (in the planning frame), for replans
};

/// The bridge's report of the plan it flies (BridgeNodelet ~active_plan).
struct BridgeReport {
  bool known{false};  ///< a report was received
  uint32_t plan_id{0};
};

/// Of the recently published plans (oldest first), the one the bridge flies: the newest
/// while it was published less than `grace` s before `now` (not reported yet) or while there
/// are no reports; else the one the bridge reports; none (invalid, the reason in *note) when
/// it reports a plan not among them or none (0: refused or abandoned). A publish time after
/// `now` (the clock jumped back) gets no grace.
ActivePlan flownPlan(const std::deque<ActivePlan>& recent, const BridgeReport& report, const ros::Time& now,
                     double grace, std::string* note);

struct StartChoice {
  StartState start;
  bool from_reference{false};  ///< sampled from the active trajectory
  bool in_motion{false};       ///< the reference moves at the start time (continuity matters)
  std::string note;            ///< why the measured state was used, when it was
};

/// Start of a plan whose trajectory begins at `t0`: the active trajectory's reference state
/// at t0 (position, velocity, acceleration, yaw and rates, joints and rates) while the robot is
/// within `tolerance` (m) of that reference; otherwise the measured pose at rest.
StartChoice chooseStart(const MeasuredState& measured, const ActivePlan& active, const ros::Time& t0,
                        const RobotConfig& robot, double tolerance);

/// A result message without stats (for failures before the planner ran).
am_msgs::PlanResult failureResult(uint32_t goal_id, uint8_t status, const std::string& reason,
                                  const std::string& frame_id, const ros::Time& stamp);

/// The planner's result as a message (status, reason, stats, final end-effector pose).
am_msgs::PlanResult resultToMsg(uint32_t goal_id, const PlanResult& result, const RobotConfig& robot,
                                const std::string& frame_id, const ros::Time& stamp);

}  // namespace am_planning::ros_adapter
