#include "am_planning/model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace am_planning {

std::string RobotConfig::validate() const {
  std::ostringstream why;
  if (body_vertices.empty()) why << "body_vertices must not be empty; ";
  if (arm.dof() < 1) why << "the arm has no movable joint; ";
  const std::string arm_why = arm.validate();
  if (!arm_why.empty()) why << arm_why << "; ";
  if (!(multirotor_mass > 0.0)) why << "multirotor_mass must be > 0 (got " << multirotor_mass << "); ";
  if (!(arm_mass >= 0.0)) why << "arm_mass must be >= 0 (got " << arm_mass << "); ";
  return why.str();
}

Eigen::Matrix3d attitudeFromFlatOutputs(const Eigen::Vector3d& acc_W, double yaw) {
  const Eigen::Vector3d thrust = acc_W + Eigen::Vector3d(0.0, 0.0, kGravity);
  const Eigen::Vector3d z_B = thrust.normalized();
  const Eigen::Vector3d x_C(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_B = z_B.cross(x_C).normalized();
  const Eigen::Vector3d x_B = y_B.cross(z_B);
  Eigen::Matrix3d R_W_B;
  R_W_B.col(0) = x_B;
  R_W_B.col(1) = y_B;
  R_W_B.col(2) = z_B;
  return R_W_B;
}

std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta) {
  return robotHullVerticesBody(robot, theta, nullptr);
}

AttitudeJacobian attitudeWithJacobian(const Eigen::Vector3d& acc_W, double yaw) {
  AttitudeJacobian J;
  const Eigen::Vector3d thrust = acc_W + Eigen::Vector3d(0.0, 0.0, kGravity);
  const double nt = thrust.norm();
  const Eigen::Vector3d z = thrust / nt;
  const Eigen::Matrix3d Dz = (Eigen::Matrix3d::Identity() - z * z.transpose()) / nt;
  const Eigen::Vector3d xc(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d dxc(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d w = z.cross(xc);
  const double nw = w.norm();
  const Eigen::Vector3d y = w / nw;
  const Eigen::Matrix3d Dy = (Eigen::Matrix3d::Identity() - y * y.transpose()) / nw;
  const Eigen::Vector3d x = y.cross(z);
  J.R.col(0) = x;
  J.R.col(1) = y;
  J.R.col(2) = z;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d dz = Dz.col(k);
    const Eigen::Vector3d dy = Dy * dz.cross(xc);
    J.dR_dacc[k].col(0) = dy.cross(z) + y.cross(dz);
    J.dR_dacc[k].col(1) = dy;
    J.dR_dacc[k].col(2) = dz;
  }
  const Eigen::Vector3d dy = Dy * z.cross(dxc);
  J.dR_dyaw.col(0) = dy.cross(z);
  J.dR_dyaw.col(1) = dy;
  J.dR_dyaw.col(2).setZero();
  return J;
}

std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta,
                                                   std::vector<PointJointJacobian>* d_dtheta) {
  std::vector<Eigen::Vector3d> v;
  robotHullVerticesBody(robot, theta, &v, d_dtheta);
  return v;
}

void robotHullVerticesBody(const RobotConfig& robot, const JointVector& theta, std::vector<Eigen::Vector3d>* vertices,
                           std::vector<PointJointJacobian>* d_dtheta) {
  // thread_local: the chain's buffers are reused instead of allocated at every sample.
  thread_local ChainPoints arm;
  robot.arm.evaluate(theta, d_dtheta != nullptr, &arm);
  const size_t nb = robot.body_vertices.size(), n = nb + arm.points.size();
  vertices->resize(n);
  std::copy(robot.body_vertices.begin(), robot.body_vertices.end(), vertices->begin());
  std::copy(arm.points.begin(), arm.points.end(), vertices->begin() + static_cast<std::ptrdiff_t>(nb));
  if (!d_dtheta) return;
  d_dtheta->resize(n);
  for (size_t k = 0; k < nb; ++k) (*d_dtheta)[k].setZero(3, robot.dof());
  std::copy(arm.points_dq.begin(), arm.points_dq.end(), d_dtheta->begin() + static_cast<std::ptrdiff_t>(nb));
}

}  // namespace am_planning
