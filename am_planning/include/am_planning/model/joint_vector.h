// Joint-space vectors of an N-joint arm (issue 22), sized at run time but kept on the stack: the
// planner's inner loops evaluate them at every sample, where a heap allocation would cost more
// than the arithmetic. ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>
#include <initializer_list>

namespace am_planning {

/// The most movable joints an arm may have (bounds the stack storage of a JointVector).
constexpr int kMaxJoints = 8;

/// One entry per movable joint of the arm, in chain order: positions (rad) or rates (rad/s).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;

/// d point / d q of a point of the arm: 3 x dof (m/rad), on the stack.
using PointJointJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints>;

/// A JointVector from its entries. (Eigen reads JointVector(a, b) as a size, not as entries.)
inline JointVector jointVector(std::initializer_list<double> values) {
  JointVector q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q(i++) = v;
  return q;
}

}  // namespace am_planning
