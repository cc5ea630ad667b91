// Small closed-form trajectories shared by the core tests.
#pragma once

#include <cmath>

#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

/// Rest-to-rest quintic along +x by D in T from p0; yaw 0, joints still (arm forward-down).
inline CoupledTrajectory moveX(const Eigen::Vector3d& p0, double D, double T) {
  PolynomialSegment pos, yaw, jnt;
  pos.duration = yaw.duration = jnt.duration = T;
  pos.coeffs = Eigen::MatrixXd::Zero(3, 6);
  pos.coeffs.col(0) = p0;
  pos.coeffs(0, 3) = 10 * D / std::pow(T, 3);
  pos.coeffs(0, 4) = -15 * D / std::pow(T, 4);
  pos.coeffs(0, 5) = 6 * D / std::pow(T, 5);
  yaw.coeffs = Eigen::MatrixXd::Zero(1, 1);
  jnt.coeffs = (Eigen::MatrixXd(2, 1) << 0.6, -0.9).finished();
  return CoupledTrajectory{PiecewisePolynomial({pos}), PiecewisePolynomial({yaw}), PiecewisePolynomial({jnt})};
}

}  // namespace am_planning
