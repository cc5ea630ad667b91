// Aerial manipulator model: multirotor + 2-DoF pitch-pitch arm (REFERENCE.md §2).
// ROS-free; Eigen only. Frames: world `map` ENU (z up), body `base_link` FLU.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace am_planning {

constexpr double kGravity = 9.81;  ///< m/s^2

/// Geometry and limits of the robot. Defaults: F550 hexrotor + 2-link arm of the paper.
struct RobotConfig {
  double shoulder_offset{0.09};  ///< d0 (m): shoulder below the CoM along body -z
  double link1_length{0.23};     ///< d1 (m)
  double link2_length{0.27};     ///< d2 (m)
  /// Body-frame points (m) of the multirotor hull, e.g. the rotor tips.
  std::vector<Eigen::Vector3d> body_vertices{{0.345, 0, 0}, {-0.345, 0, 0}, {0, 0.345, 0}, {0, -0.345, 0}};
  Eigen::Vector2d joint_min{0.40, -1.0};  ///< rad
  Eigen::Vector2d joint_max{3.14, 1.57};  ///< rad
  double multirotor_mass{2.58};  ///< kg
  double arm_mass{0.35};         ///< kg

  /// Empty when valid, else the reason (names the field and value).
  std::string validate() const;
};

/// Arm points in the body frame (m) and the approach direction (unit).
struct ArmKinematics {
  Eigen::Vector3d shoulder, elbow, end_effector;
  Eigen::Vector3d approach;  ///< u2, direction of link 2
};

/// Forward kinematics in the body frame: angles from body +x, positive towards body -z.
ArmKinematics armForwardKinematics(const RobotConfig& robot, const Eigen::Vector2d& theta);

/// Attitude R_W_B from differential flatness: thrust axis along (acc + g e3), heading yaw.
Eigen::Matrix3d attitudeFromFlatOutputs(const Eigen::Vector3d& acc_W, double yaw);

/// R_W_B and its partial derivatives w.r.t. the acceleration components and the yaw,
/// for analytic gradients of hull-vertex constraints through the tilt.
struct AttitudeJacobian {
  Eigen::Matrix3d R;
  Eigen::Matrix3d dR_dacc[3];
  Eigen::Matrix3d dR_dyaw;
};
AttitudeJacobian attitudeWithJacobian(const Eigen::Vector3d& acc_W, double yaw);

/// Body-frame vertices of the dynamic robot polyhedron: body vertices, shoulder, elbow, end-effector.
std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const Eigen::Vector2d& theta);

/// The same vertices (same order) with d vertex / d theta (3 x 2 each; zero for body points).
std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const Eigen::Vector2d& theta,
                                                   std::vector<Eigen::Matrix<double, 3, 2>>* d_dtheta);

}  // namespace am_planning
