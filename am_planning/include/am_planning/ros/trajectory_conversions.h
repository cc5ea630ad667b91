// Conversions between the core am_planning::CoupledTrajectory and am_msgs/CoupledTrajectory.
// ROS side only (never included by the core). Layout of the message: am_msgs/msg/CoupledTrajectory.msg.
#pragma once

#include <am_msgs/CoupledTrajectory.h>
#include <ros/time.h>

#include <string>
#include <vector>

#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning::ros_conv {

/// Stamp and identity of a trajectory message. `start` is the time at which tau = 0 of
/// segment 0 is to be flown (header.stamp); `frame_id` the frame of the positions.
struct TrajectoryMsgInfo {
  std::string frame_id{"map"};
  ros::Time start;
  uint32_t plan_id{0};
  uint32_t goal_id{0};                   ///< the goal it flies to (0: none)
  std::vector<std::string> joint_names;  ///< the two arm joints, as the servos know them
};

/// Core -> message. Throws std::invalid_argument if the trajectory is empty, its signals
/// have the wrong dimensions (3, 1, 2) or their segment durations differ. Segments of one
/// signal with fewer coefficients than the highest degree are padded with zeros.
am_msgs::CoupledTrajectory toMsg(const CoupledTrajectory& traj, const TrajectoryMsgInfo& info);

/// Message -> core. Returns false and the reason in *why (if given) when the message is
/// malformed: no segments, a duration <= 0 or not finite, coefficient arrays of the wrong
/// size, non-finite coefficients, or joint_names present but not exactly two.
bool fromMsg(const am_msgs::CoupledTrajectory& msg, CoupledTrajectory* traj, std::string* why = nullptr);

/// The metadata (header + plan id + joint names) of a message.
TrajectoryMsgInfo infoFromMsg(const am_msgs::CoupledTrajectory& msg);

}  // namespace am_planning::ros_conv
