#include "am_planning/model/robot_model.h"

#include <cmath>
#include <sstream>

namespace am_planning {

std::string RobotConfig::validate() const {
  std::ostringstream why;
  if (!(shoulder_offset >= 0.0)) why << "shoulder_offset must be >= 0 (got " << shoulder_offset << "); ";
  if (!(link1_length > 0.0)) why << "link1_length must be > 0 (got " << link1_length << "); ";
  if (!(link2_length > 0.0)) why << "link2_length must be > 0 (got " << link2_length << "); ";
  if (body_vertices.empty()) why << "body_vertices must not be empty; ";
  for (int j = 0; j < 2; ++j)
    if (!(joint_min(j) < joint_max(j)))
      why << "joint_min[" << j << "] must be < joint_max[" << j << "] (got " << joint_min(j) << ", " << joint_max(j)
          << "); ";
  if (!(multirotor_mass > 0.0)) why << "multirotor_mass must be > 0 (got " << multirotor_mass << "); ";
  if (!(arm_mass >= 0.0)) why << "arm_mass must be >= 0 (got " << arm_mass << "); ";
  return why.str();
}

ArmKinematics armForwardKinematics(const RobotConfig& robot, const Eigen::Vector2d& theta) {
  ArmKinematics k;
  const Eigen::Vector3d u1(std::cos(theta(0)), 0.0, -std::sin(theta(0)));
  const double t12 = theta(0) + theta(1);
  k.approach = Eigen::Vector3d(std::cos(t12), 0.0, -std::sin(t12));
  k.shoulder = Eigen::Vector3d(0.0, 0.0, -robot.shoulder_offset);
  k.elbow = k.shoulder + robot.link1_length * u1;
  k.end_effector = k.elbow + robot.link2_length * k.approach;
  return k;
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

std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const Eigen::Vector2d& theta) {
  const ArmKinematics k = armForwardKinematics(robot, theta);
  std::vector<Eigen::Vector3d> v = robot.body_vertices;
  v.push_back(k.shoulder);
  v.push_back(k.elbow);
  v.push_back(k.end_effector);
  return v;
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

std::vector<Eigen::Vector3d> robotHullVerticesBody(const RobotConfig& robot, const Eigen::Vector2d& theta,
                                                   std::vector<Eigen::Matrix<double, 3, 2>>* d_dtheta) {
  std::vector<Eigen::Vector3d> v = robotHullVerticesBody(robot, theta);
  if (d_dtheta) {
    d_dtheta->assign(v.size(), Eigen::Matrix<double, 3, 2>::Zero());
    const double t12 = theta(0) + theta(1);
    const Eigen::Vector3d du1(-std::sin(theta(0)), 0.0, -std::cos(theta(0)));
    const Eigen::Vector3d du2(-std::sin(t12), 0.0, -std::cos(t12));
    const size_t elbow = v.size() - 2, ee = v.size() - 1;
    (*d_dtheta)[elbow].col(0) = robot.link1_length * du1;
    (*d_dtheta)[ee].col(0) = robot.link1_length * du1 + robot.link2_length * du2;
    (*d_dtheta)[ee].col(1) = robot.link2_length * du2;
  }
  return v;
}

}  // namespace am_planning
