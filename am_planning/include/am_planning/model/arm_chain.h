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
#include <string>
#include <vector>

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
  std::vector<Eigen::Matrix3Xd> points_dq;
  Eigen::Matrix3d R_tip{Eigen::Matrix3d::Identity()};  ///< rotation base link -> end-effector link
  Eigen::Vector3d approach{Eigen::Vector3d::UnitX()};  ///< unit, the end-effector link's approach axis
  Eigen::Matrix3Xd approach_dq;                        ///< d approach / d q (3 x dof), when asked for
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
  ChainPoints evaluate(const Eigen::VectorXd& q, bool with_jacobian = false) const;
  /// Empty when every limit is ordered and every axis is a unit vector, else the reason.
  std::string validate() const;
};

}  // namespace am_planning
