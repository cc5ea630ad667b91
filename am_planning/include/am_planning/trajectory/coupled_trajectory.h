// The coupled trajectory of multirotor and arm in the flat outputs y = [x, yaw, theta].
// ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>

#include "am_planning/model/robot_model.h"
#include "am_planning/trajectory/piecewise_polynomial.h"

namespace am_planning {

/// Full state at one instant, everything in the world frame `map` unless named otherwise.
struct CoupledState {
  double t{0.0};  ///< s since trajectory start
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      ///< m, multirotor CoM
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< m/s
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2
  Eigen::Vector3d jerk{Eigen::Vector3d::Zero()};          ///< m/s^3
  double yaw{0.0};       ///< rad
  double yaw_rate{0.0};  ///< rad/s
  JointVector joints;       ///< rad, one per joint of the arm
  JointVector joint_rates;  ///< rad/s
  Eigen::Matrix3d R_W_B{Eigen::Matrix3d::Identity()};   ///< attitude from flatness
  Eigen::Vector3d ee_position{Eigen::Vector3d::Zero()};  ///< m, x_e
  Eigen::Vector3d ee_direction{Eigen::Vector3d::UnitX()};  ///< unit approach direction a_e
};

/// Position (3-D), yaw (1-D) and joint (N-D) polynomials over the same segment durations.
struct CoupledTrajectory {
  PiecewisePolynomial position;
  PiecewisePolynomial yaw;
  PiecewisePolynomial joints;

  double duration() const { return position.duration(); }
  bool empty() const { return position.numSegments() == 0; }

  /// Samples the full state at t (clamped to [0, T]); attitude and end-effector use robot.
  CoupledState sample(const RobotConfig& robot, double t) const;

  /// The trajectory from t on, t becoming its zero (PiecewisePolynomial::tailFrom; 0 <= t < T).
  CoupledTrajectory tailFrom(double t) const {
    return CoupledTrajectory{position.tailFrom(t), yaw.tailFrom(t), joints.tailFrom(t)};
  }
  /// The trajectory on [0, t] (0 < t <= T) followed by `next` (its zero at t).
  CoupledTrajectory headThen(double t, const CoupledTrajectory& next) const {
    return CoupledTrajectory{position.headTo(t).followedBy(next.position), yaw.headTo(t).followedBy(next.yaw),
                             joints.headTo(t).followedBy(next.joints)};
  }
};

}  // namespace am_planning
