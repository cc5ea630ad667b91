#include "am_planning/model/arm_chain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace am_planning {

ChainPoints ArmChain::evaluate(const JointVector& q, bool with_jacobian) const {
  ChainPoints out;
  evaluate(q, with_jacobian, &out);
  return out;
}

namespace {

bool isIdentity(const Eigen::Matrix3d& R) { return R == Eigen::Matrix3d::Identity(); }

/// The chain is exactly the pitch-pitch arm (both axes +y, no rotation in the fixed frames, joint
/// 1 straight below the base, joint 2 and the tip along +x, approach +x): its closed form is
/// then evaluated, cheaper and with the rounding of the paper's formulas.
bool exactPitchPitch(const ArmChain& c) {
  if (c.joints.size() != 2) return false;
  const ChainJoint &j1 = c.joints[0], &j2 = c.joints[1];
  const Eigen::Vector3d o1 = j1.T_prev_joint.translation(), o2 = j2.T_prev_joint.translation(),
                        tip = c.T_last_tip.translation();
  return j1.axis == Eigen::Vector3d::UnitY() && j2.axis == Eigen::Vector3d::UnitY() &&
         isIdentity(j1.T_prev_joint.linear()) && isIdentity(j2.T_prev_joint.linear()) &&
         isIdentity(c.T_last_tip.linear()) && c.approach_axis == Eigen::Vector3d::UnitX() && o1.x() == 0.0 &&
         o1.y() == 0.0 && o2.y() == 0.0 && o2.z() == 0.0 && tip.y() == 0.0 && tip.z() == 0.0;
}

/// The pitch-pitch closed form (REFERENCE.md section 2): angles from body +x towards body -z.
void pitchPitchClosedForm(const ArmChain& c, const JointVector& q, bool with_jacobian, ChainPoints* out) {
  const Eigen::Vector3d shoulder = c.joints[0].T_prev_joint.translation();
  const double d1 = c.joints[1].T_prev_joint.translation().x(), d2 = c.T_last_tip.translation().x();
  const Eigen::Vector3d u1(std::cos(q(0)), 0.0, -std::sin(q(0)));
  const double t12 = q(0) + q(1);
  const Eigen::Vector3d u2(std::cos(t12), 0.0, -std::sin(t12));
  out->points.resize(3);
  out->points[0] = shoulder;
  out->points[1] = shoulder + d1 * u1;
  out->points[2] = out->points[1] + d2 * u2;
  out->approach = u2;
  out->R_tip << u2.x(), 0.0, -u2.z(), 0.0, 1.0, 0.0, u2.z(), 0.0, u2.x();  // about +y by t12
  if (!with_jacobian) return;
  const Eigen::Vector3d du1(-std::sin(q(0)), 0.0, -std::cos(q(0))), du2(-std::sin(t12), 0.0, -std::cos(t12));
  out->points_dq.resize(3);
  for (PointJointJacobian& J : out->points_dq) J.setZero(3, 2);
  out->points_dq[1].col(0) = d1 * du1;
  out->points_dq[2].col(0) = d1 * du1 + d2 * du2;
  out->points_dq[2].col(1) = d2 * du2;
  out->approach_dq.resize(3, 2);
  out->approach_dq.col(0) = du2;
  out->approach_dq.col(1) = du2;
}

}  // namespace

void ArmChain::evaluate(const JointVector& q, bool with_jacobian, ChainPoints* out) const {
  const int n = dof();
  if (q.size() != n) {
    std::ostringstream why;
    why << "ArmChain: " << q.size() << " joint positions for a chain of " << n << " joints";
    throw std::invalid_argument(why.str());
  }
  if (exactPitchPitch(*this)) {
    pitchPitchClosedForm(*this, q, with_jacobian, out);
    return;
  }
  out->points.resize(static_cast<size_t>(n) + 1);
  Eigen::Vector3d joint_axis_B[kMaxJoints];  // rotation axes in the base frame
  // The frame as rotation and origin (3x3 and 3-vector products: this runs at every sample of
  // every NLP evaluation, where 4x4 transforms would cost twice as much).
  Eigen::Matrix3d R_B_frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_B_frame = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = joints[static_cast<size_t>(i)];
    p_B_frame += R_B_frame * j.T_prev_joint.translation();
    R_B_frame = R_B_frame * j.T_prev_joint.linear();
    out->points[static_cast<size_t>(i)] = p_B_frame;
    joint_axis_B[i] = R_B_frame * j.axis;
    // Rodrigues: R(axis, q) = c I + s [axis]x + (1 - c) axis axis^T.
    const double c = std::cos(q(i)), s = std::sin(q(i));
    Eigen::Matrix3d K;
    K << 0.0, -j.axis.z(), j.axis.y(), j.axis.z(), 0.0, -j.axis.x(), -j.axis.y(), j.axis.x(), 0.0;
    const Eigen::Matrix3d R_joint = c * Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * j.axis * j.axis.transpose();
    R_B_frame = R_B_frame * R_joint;
  }
  p_B_frame += R_B_frame * T_last_tip.translation();
  R_B_frame = R_B_frame * T_last_tip.linear();
  out->points.back() = p_B_frame;
  out->R_tip = R_B_frame;
  out->approach = out->R_tip * approach_axis;
  if (!with_jacobian) return;
  // A revolute joint i moves every point after it on a circle about its axis through its origin:
  // d p / d q_i = w_i x (p - o_i); the approach direction turns with it: d a / d q_i = w_i x a.
  out->points_dq.resize(out->points.size());
  for (PointJointJacobian& J : out->points_dq) J.setZero(3, n);
  out->approach_dq.setZero(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& w = joint_axis_B[i];
    const Eigen::Vector3d& o = out->points[static_cast<size_t>(i)];
    for (size_t k = static_cast<size_t>(i) + 1; k < out->points.size(); ++k)
      out->points_dq[k].col(i) = w.cross(out->points[k] - o);
    out->approach_dq.col(i) = w.cross(out->approach);
  }
}

JointVector ArmChain::lowerLimits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints[static_cast<size_t>(i)].lower;
  return v;
}

JointVector ArmChain::upperLimits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints[static_cast<size_t>(i)].upper;
  return v;
}

void ArmChain::capRates(JointVector* rates) const {
  for (int j = 0; j < std::min<int>(dof(), static_cast<int>(rates->size())); ++j)
    (*rates)(j) = std::min((*rates)(j), joints[static_cast<size_t>(j)].velocity);
}

std::string ArmChain::validate() const {
  std::ostringstream why;
  if (dof() > kMaxJoints) {
    why << "the chain " << base_link << " -> " << tip_link << " has " << dof() << " movable joints, more than the "
        << kMaxJoints << " the planner takes";
    return why.str();
  }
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

std::string PitchPitchArm::validate() const {
  std::ostringstream why;
  if (!(shoulder_offset >= 0.0)) why << "shoulder_offset must be >= 0 (got " << shoulder_offset << "); ";
  if (!(link1_length > 0.0)) why << "link1_length must be > 0 (got " << link1_length << "); ";
  if (!(link2_length > 0.0)) why << "link2_length must be > 0 (got " << link2_length << "); ";
  for (int j = 0; j < 2; ++j)
    if (!(joint_min(j) < joint_max(j)))
      why << "joint_min[" << j << "] must be < joint_max[" << j << "] (got " << joint_min(j) << ", " << joint_max(j)
          << "); ";
  return why.str();
}

ArmChain pitchPitchChain(const PitchPitchArm& arm) {
  ArmChain c;
  c.base_link = "base_link";
  c.tip_link = "end_effector";
  const double inf = std::numeric_limits<double>::infinity();
  ChainJoint j1{"joint1", Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -arm.shoulder_offset)),
                Eigen::Vector3d::UnitY(), arm.joint_min(0), arm.joint_max(0), inf};
  ChainJoint j2{"joint2", Eigen::Isometry3d(Eigen::Translation3d(arm.link1_length, 0.0, 0.0)), Eigen::Vector3d::UnitY(),
                arm.joint_min(1), arm.joint_max(1), inf};
  c.joints = {j1, j2};
  c.T_last_tip = Eigen::Isometry3d(Eigen::Translation3d(arm.link2_length, 0.0, 0.0));
  return c;
}

namespace {

bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-9; }
bool unrotated(const Eigen::Isometry3d& T) { return (T.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9; }

}  // namespace

std::optional<PitchPitchArm> asPitchPitch(const ArmChain& chain, std::string* why_out) {
  std::ostringstream why;
  if (chain.dof() != 2) {
    why << "the chain " << chain.base_link << " -> " << chain.tip_link << " has " << chain.dof()
        << " movable joints, not 2";
  } else {
    const ChainJoint &j1 = chain.joints[0], &j2 = chain.joints[1];
    const Eigen::Vector3d o1 = j1.T_prev_joint.translation(), o2 = j2.T_prev_joint.translation(),
                          tip = chain.T_last_tip.translation();
    const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
    if (!near(j1.axis, y) || !near(j2.axis, y))
      why << "joints '" << j1.name << "' and '" << j2.name << "' must both turn about +y";
    else if (!unrotated(j1.T_prev_joint) || !(std::abs(o1.x()) < 1e-9 && std::abs(o1.y()) < 1e-9 && o1.z() <= 0.0))
      why << "joint '" << j1.name << "' must sit straight below " << chain.base_link << ", unrotated (origin "
          << o1.transpose() << ")";
    else if (!unrotated(j2.T_prev_joint) || !near(o2, Eigen::Vector3d(o2.x(), 0, 0)) || !(o2.x() > 0.0))
      why << "joint '" << j2.name << "' must sit along link 1's +x, unrotated (origin " << o2.transpose() << ")";
    else if (!unrotated(chain.T_last_tip) || !near(tip, Eigen::Vector3d(tip.x(), 0, 0)) || !(tip.x() > 0.0))
      why << "link '" << chain.tip_link << "' must sit along link 2's +x, unrotated (origin " << tip.transpose() << ")";
    else if (!near(chain.approach_axis, Eigen::Vector3d::UnitX()))
      why << "the approach axis must be the end-effector link's +x";
    if (why.str().empty()) {
      PitchPitchArm arm;
      arm.shoulder_offset = -o1.z();
      arm.link1_length = o2.x();
      arm.link2_length = tip.x();
      arm.joint_min = Eigen::Vector2d(j1.lower, j2.lower);
      arm.joint_max = Eigen::Vector2d(j1.upper, j2.upper);
      return arm;
    }
  }
  if (why_out) *why_out = why.str();
  return std::nullopt;
}

}  // namespace am_planning
