// A serial arm of N revolute joints on the multirotor body (issue 22): the chain from the body
// (the base link) to the end-effector link, as a URDF describes it (io/urdf_chain.h reads one),
// and its forward kinematics with the analytic Jacobians the NLP needs. ROS-free; Eigen only.
//
// Frames: every pose is in the base link frame (the multirotor body, FLU as the URDF's), lengths
// in m, angles in rad. Joint i turns its own frame about `axis` by q_i, exactly as the URDF
// defines the joint's position (so theta_i of a plan is the URDF's joint position).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "am_planning/model/joint_vector.h"

namespace am_planning {

/// One movable (revolute) joint of the chain.
struct ChainJoint {
  std::string name;
  /// The previous movable joint's frame (the base link for the first joint) -> this joint's
  /// frame at q = 0, with the fixed joints between them folded in.
  Eigen::Isometry3d T_prev_joint{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};  ///< unit, in this joint's frame
  double lower{0.0};                               ///< rad, position limit
  double upper{0.0};                               ///< rad, position limit
  double velocity{0.0};                            ///< rad/s, the URDF's velocity limit (often a placeholder)
};

/// The points of the chain at one configuration, in the base link frame.
struct ChainPoints {
  /// The origin of every movable joint in chain order, then the end effector (dof() + 1 points).
  std::vector<Eigen::Vector3d> points;
  /// d points[k] / d q (3 x dof), when asked for; a point does not move with the joints after it.
  std::vector<PointJointJacobian> points_dq;
  Eigen::Matrix3d R_tip{Eigen::Matrix3d::Identity()};  ///< rotation base link -> end-effector link
  Eigen::Vector3d approach{Eigen::Vector3d::UnitX()};  ///< unit, the end-effector link's approach axis
  PointJointJacobian approach_dq;                      ///< d approach / d q (3 x dof), when asked for

  const Eigen::Vector3d& endEffector() const { return points.back(); }
};

struct ArmChain {
  std::string base_link;  ///< the multirotor body's link
  std::string tip_link;   ///< the end-effector link
  std::vector<ChainJoint> joints;
  /// The last movable joint's frame (the base link when there is none) -> the end-effector link.
  Eigen::Isometry3d T_last_tip{Eigen::Isometry3d::Identity()};
  /// The approach direction, in the end-effector link's frame (unit; default its +x axis).
  Eigen::Vector3d approach_axis{Eigen::Vector3d::UnitX()};

  int dof() const { return static_cast<int>(joints.size()); }
  /// Forward kinematics at q (rad, dof() entries; throws std::invalid_argument otherwise).
  ChainPoints evaluate(const JointVector& q, bool with_jacobian = false) const;
  /// The same into *out, reusing its storage (no allocation once it has the chain's size).
  void evaluate(const JointVector& q, bool with_jacobian, ChainPoints* out) const;
  JointVector lowerLimits() const;  ///< rad
  JointVector upperLimits() const;  ///< rad
  /// Caps each of `rates` (rad/s, one per joint) by the joint's velocity limit: a URDF must give
  /// one, and many carry a placeholder, so the configured rate is usually the smaller.
  void capRates(JointVector* rates) const;
  /// Empty when every limit is ordered and every axis is a unit vector, else the reason.
  std::string validate() const;
};

/// The paper's 2-joint pitch-pitch arm: joint 1 `shoulder_offset` straight below the base link,
/// both joints about +y (angles from body +x, positive towards body -z), joint 2 at
/// `link1_length` along link 1, the end effector at `link2_length` along link 2, which is the
/// approach direction. Its end configuration has a closed form (planner_end_config.cpp).
struct PitchPitchArm {
  double shoulder_offset{0.09};           ///< d0 (m)
  double link1_length{0.23};              ///< d1 (m)
  double link2_length{0.27};              ///< d2 (m)
  Eigen::Vector2d joint_min{0.40, -1.0};  ///< rad
  Eigen::Vector2d joint_max{3.14, 1.57};  ///< rad
  /// Empty when valid, else the reason (names the field and value).
  std::string validate() const;
};

/// That arm as a chain base_link -> end_effector with joints joint1, joint2 (no velocity limit:
/// the planner's joint_rate_max holds).
ArmChain pitchPitchChain(const PitchPitchArm& arm);

/// The chain's pitch-pitch geometry when it has that form, else nullopt and (optional) *why
/// says what differs.
std::optional<PitchPitchArm> asPitchPitch(const ArmChain& chain, std::string* why = nullptr);

}  // namespace am_planning
