// What a plan is asked for, ROS-free (Eigen only): the robot's dynamic limits, the state
// planning starts from and the end-effector goal. The planner, the audit and the guards take
// these; they sit below the trajectory types so that every layer above may use them.
// Units: metres, radians, seconds.
#pragma once

#include <Eigen/Core>

#include "am_planning/model/joint_vector.h"

namespace am_planning {

enum class DirectionMode { kNone = 0, kFixed = 1, kRange = 2 };  ///< = am_msgs/EeGoal DIRECTION_*

/// Dynamic limits (paper eq. 20g,h), per axis / per joint.
struct DynamicLimits {
  Eigen::Vector3d v_max{1.5, 1.5, 1.5};       ///< m/s
  Eigen::Vector3d a_max{1.0, 1.0, 1.0};       ///< m/s^2
  double yaw_rate_max{0.1};                   ///< rad/s
  JointVector joint_rate_max{jointVector({0.2, 0.2})};  ///< rad/s, one per joint
};

/// The state planning starts from: at rest for a fresh plan, or the current reference
/// state for a replan while flying (so the command stays continuous).
struct StartState {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      ///< m
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< m/s
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2
  double yaw{0.0};                                        ///< rad
  double yaw_rate{0.0};                                   ///< rad/s
  JointVector joints{jointVector({0.6, -0.9})};           ///< rad, one per joint
  JointVector joint_rates{JointVector::Zero(2)};          ///< rad/s
};

struct EeGoal {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< m, x_ed
  DirectionMode mode{DirectionMode::kNone};
  Eigen::Vector3d direction{Eigen::Vector3d::UnitX()};  ///< unit a_ed (kFixed)
  Eigen::Vector3d direction_min{-Eigen::Vector3d::Ones()};  ///< per component (kRange)
  Eigen::Vector3d direction_max{Eigen::Vector3d::Ones()};
};

struct PlanRequest {
  StartState start;
  EeGoal goal;
};

}  // namespace am_planning
