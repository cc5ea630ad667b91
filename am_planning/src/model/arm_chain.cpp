#include "am_planning/model/arm_chain.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace am_planning {

ChainPoints ArmChain::evaluate(const Eigen::VectorXd& q, bool with_jacobian) const {
  const int n = dof();
  if (q.size() != n) {
    std::ostringstream why;
    why << "ArmChain: " << q.size() << " joint positions for a chain of " << n << " joints";
    throw std::invalid_argument(why.str());
  }
  ChainPoints out;
  std::vector<Eigen::Vector3d> joint_axis_B(static_cast<size_t>(n));  // rotation axes in the base frame
  Eigen::Isometry3d T_B_frame = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = joints[static_cast<size_t>(i)];
    T_B_frame = T_B_frame * j.T_prev_joint;
    out.points.push_back(T_B_frame.translation());
    joint_axis_B[static_cast<size_t>(i)] = T_B_frame.linear() * j.axis;
    T_B_frame = T_B_frame * Eigen::AngleAxisd(q(i), j.axis);
  }
  T_B_frame = T_B_frame * T_last_tip;
  out.points.push_back(T_B_frame.translation());
  out.R_tip = T_B_frame.linear();
  out.approach = out.R_tip * approach_axis;
  if (!with_jacobian) return out;
  // A revolute joint i moves every point after it on a circle about its axis through its origin:
  // d p / d q_i = w_i x (p - o_i); the approach direction turns with it: d a / d q_i = w_i x a.
  out.points_dq.assign(out.points.size(), Eigen::Matrix3Xd::Zero(3, n));
  out.approach_dq = Eigen::Matrix3Xd::Zero(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& w = joint_axis_B[static_cast<size_t>(i)];
    const Eigen::Vector3d& o = out.points[static_cast<size_t>(i)];
    for (size_t k = static_cast<size_t>(i) + 1; k < out.points.size(); ++k) out.points_dq[k].col(i) = w.cross(out.points[k] - o);
    out.approach_dq.col(i) = w.cross(out.approach);
  }
  return out;
}

std::string ArmChain::validate() const {
  std::ostringstream why;
  for (const ChainJoint& j : joints) {
    if (!(std::abs(j.axis.norm() - 1.0) < 1e-9)) why << "joint '" << j.name << "': axis is not a unit vector";
    else if (!(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper))
      why << "joint '" << j.name << "': position limits [" << j.lower << ", " << j.upper << "] rad are not ordered";
    else if (!(j.velocity > 0.0)) why << "joint '" << j.name << "': velocity limit " << j.velocity << " rad/s is not positive";
    if (!why.str().empty()) return why.str();
  }
  if (!(std::abs(approach_axis.norm() - 1.0) < 1e-9)) return "the approach axis is not a unit vector";
  return "";
}

}  // namespace am_planning
