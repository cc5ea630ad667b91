// Aerial manipulator model: multirotor + a serial arm of N revolute joints (REFERENCE.md §2; issue 22).
// ROS-free; Eigen only. Frames: world `map` ENU (z up), body `base_link` FLU.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "am_planning/model/arm_chain.h"
#include "am_planning/model/joint_vector.h"

namespace am_planning {

constexpr double kGravity = 9.81;  ///< m/s^2

/// Geometry and limits of the robot. Defaults: F550 hexrotor + the paper's 2-link arm.
struct RobotConfig {
  /// Body-frame points (m) of the multirotor hull, e.g. the rotor tips.
  std::vector<Eigen::Vector3d> body_vertices{{0.345, 0, 0}, {-0.345, 0, 0}, {0, 0.345, 0}, {0, -0.345, 0}};
  /// The arm: the chain from the body (base link) to the end-effector link, with its joint
  /// position limits (from a URDF, io/urdf_chain.h, or robot.yaml's pitch-pitch keys).
  ArmChain arm{pitchPitchChain(PitchPitchArm{})};
  double multirotor_mass{2.58};  ///< kg
  double arm_mass{0.35};         ///< kg

  int dof() const { return arm.dof(); }
  JointVector jointMin() const { return arm.lowerLimits(); }  ///< rad
  JointVector jointMax() const { return arm.upperLimits(); }  ///< rad
  /// Empty when valid, else the reason (names the field and value).
  std::string validate() const;
};

/// Forward kinematics of the arm in the body frame at joints q (rad, robot.dof() entries): every
/// joint origin, then the end effector, and the approach direction (ArmChain::evaluate).
inline ChainPoints armForwardKinematics(const RobotConfig& robot, const JointVector& q) { return robot.arm.evaluate(q); }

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

/// Body-frame vertices of the dynamic robot polyhedron: body vertices, then every joint origin
/// of the arm and its end effector (ArmChain::evaluate's points).
std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta);

/// The same vertices (same order) with d vertex / d theta (3 x dof each; zero for body points).
std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta,
                                                   std::vector<PointJointJacobian>* d_dtheta);

/// The same into *vertices (and *d_dtheta when not null), reusing their storage: no allocation
/// once they have the hull's size (the NLP evaluates this at every sample).
void robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta, std::vector<Eigen::Vector3d>* vertices,
                           std::vector<PointJointJacobian>* d_dtheta);

}  // namespace am_planning
