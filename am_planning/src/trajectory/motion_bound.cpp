#include "am_planning/trajectory/motion_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace am_planning {

namespace {

constexpr int kMaxCoeffs = 8;  // degree 7 at most (the position is quintic today)

/// |d^m p / dt^m| anywhere within hw of tau, from the derivatives at tau:
/// sum_k |p^(k)(tau)| hw^(k - m) / (k - m)!.
class DerivativeBound {
 public:
  DerivativeBound(const PolynomialView& p, double tau, double hw)
      : n_(std::min(p.num_coeffs, kMaxCoeffs)), hw_(hw), too_long_(p.num_coeffs > kMaxCoeffs) {
    for (int k = 0; k < n_; ++k) abs_[k] = std::abs(p.derivative(tau, k));
  }
  double atMost(int m) const {
    // Terms left out would make it no bound: a longer polynomial bounds nothing (check in full).
    if (too_long_) return std::numeric_limits<double>::infinity();
    double sum = 0.0, term = 1.0;
    for (int k = m; k < n_; ++k) {
      sum += abs_[k] * term;
      term *= hw_ / static_cast<double>(k - m + 1);
    }
    return sum;
  }
  /// How far the m-th derivative can move from its value at tau.
  double change(int m) const { return atMost(m) - (m < n_ ? abs_[m] : 0.0); }

 private:
  int n_;
  double hw_;
  bool too_long_;
  double abs_[kMaxCoeffs]{};
};

}  // namespace

double hullRadius(const RobotConfig& robot) {
  double r = robot.arm.joints.empty() ? robot.arm.T_last_tip.translation().norm()
                                      : robot.arm.joints.front().T_prev_joint.translation().norm() + armReach(robot);
  for (const auto& bv : robot.body_vertices) r = std::max(r, bv.norm());
  return r;
}

double armReach(const RobotConfig& robot) {
  double reach = robot.arm.T_last_tip.translation().norm();
  for (size_t i = 1; i < robot.arm.joints.size(); ++i) reach += robot.arm.joints[i].T_prev_joint.translation().norm();
  return reach;
}

MotionBound boundMotion(const SegmentPolynomials& seg, double tau, double hw, double hull_radius, double arm_reach) {
  MotionBound b;
  Eigen::Vector3d thrust, accel_change, jerk_max;
  for (int d = 0; d < 3; ++d) {
    const DerivativeBound p(seg.position[d], tau, hw);
    b.speed_max(d) = p.atMost(1);
    b.accel_max(d) = p.atMost(2);
    jerk_max(d) = p.atMost(3);
    accel_change(d) = p.change(2);
    thrust(d) = seg.position[d].derivative(tau, 2);
  }
  thrust.z() += kGravity;
  const DerivativeBound yaw(seg.yaw, tau, hw);
  b.yaw_rate_max = yaw.atMost(1);
  double joint_speed = 0.0;
  b.joint_rate_max.resize(seg.num_joints);
  b.joint_low.resize(seg.num_joints);
  b.joint_high.resize(seg.num_joints);
  for (int d = 0; d < seg.num_joints; ++d) {
    const DerivativeBound th(seg.joints[d], tau, hw);
    const double at = seg.joints[d].derivative(tau, 0);
    b.joint_rate_max(d) = th.atMost(1);
    b.joint_low(d) = at - th.change(0);
    b.joint_high(d) = at + th.change(0);
    joint_speed += b.joint_rate_max(d);
  }
  b.com_speed = b.speed_max.norm();
  const double n_min = thrust.norm() - accel_change.norm(), n_max = thrust.norm() + accel_change.norm();
  const double nz_min = thrust.z() - accel_change.z();
  if (!(n_min > 0.0 && nz_min > 0.0)) return b;
  const double z_rate = jerk_max.norm() / n_min;
  const double y_rate = (z_rate + b.yaw_rate_max) * n_max / nz_min;
  const double x_rate = y_rate + z_rate;
  b.hull_speed = b.com_speed + hull_radius * std::sqrt(x_rate * x_rate + y_rate * y_rate + z_rate * z_rate) +
                 arm_reach * joint_speed;
  b.bounded = std::isfinite(b.hull_speed);
  return b;
}

}  // namespace am_planning
