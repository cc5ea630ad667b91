// Minimum-control-effort spline of one channel (MINCO-style, Wang et al. T-RO 2022):
// for fixed interior waypoints and segment durations, the spline of degree 2s-1 that
// minimises integral |d^s y/dt^s|^2 is unique, C^(2s-2) at the waypoints, and follows from
// one linear solve. Its coefficients are linear in the waypoints and the boundary states,
// so forward sensitivities to waypoints, end value and durations are cheap.
// ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "am_planning/trajectory/piecewise_polynomial.h"

namespace am_planning {

/// k-th derivative of the monomial basis [1, tau, ..., tau^(N-1)] at tau (row vector).
Eigen::RowVectorXd monomialBasis(int num_coeffs, double tau, int derivative);

/// Gram matrix of the k-th derivative over [0, T]: integral beta_k^T beta_k dtau.
/// With dQ/dT when dQ is non-null.
Eigen::MatrixXd derivativeGram(int num_coeffs, int derivative, double T, Eigen::MatrixXd* dQ = nullptr);

class MincoSpline {
 public:
  /// s: the minimised derivative (3 = jerk, quintic; 2 = acceleration, cubic); dim: channel width.
  MincoSpline(int s, int dim) : s_(s), dim_(dim) {}

  /// head, tail: s x dim (rows = derivative 0..s-1 at t = 0 and t = T);
  /// waypoints: (n-1) x dim; durations: n, all > 0. Solves for the coefficients and,
  /// when with_sensitivity, their derivatives to waypoints, tail value and durations.
  void build(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail, const Eigen::MatrixXd& waypoints,
             const Eigen::VectorXd& durations, bool with_sensitivity);

  int s() const { return s_; }
  int dim() const { return dim_; }
  int numSegments() const { return n_; }
  int numCoeffs() const { return 2 * s_; }  ///< per segment and dimension
  /// 2s*n x dim; segment i occupies rows [2s*i, 2s*i + 2s), row k multiplies tau^k.
  const Eigen::MatrixXd& coeffs() const { return C_; }
  /// dC[:, d] / d waypoint(j, d) = Gq.col(j) (the same for every dimension).
  const Eigen::MatrixXd& dCdWaypoint() const { return Gq_; }
  /// dC[:, d] / d tail(0, d) (end value; the other tail rows are held constant).
  const Eigen::VectorXd& dCdTailValue() const { return Gtail_; }
  /// dC / dT_l (2s*n x dim).
  const Eigen::MatrixXd& dCdDuration(int l) const { return GT_[l]; }
  const Eigen::VectorXd& durations() const { return T_; }

  /// integral over the whole spline of |d^k y|^2 (summed over dims); gradients w.r.t. the
  /// coefficients (same shape as coeffs()) and the durations directly (C held fixed).
  double effort(int derivative, Eigen::MatrixXd* dJdC, Eigen::VectorXd* dJdT) const;

  /// The spline as a PiecewisePolynomial (dim x 2s coefficients per segment).
  PiecewisePolynomial toPolynomial() const;

 private:
  int s_, dim_;
  int n_{0};
  Eigen::VectorXd T_;
  Eigen::MatrixXd M_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::MatrixXd C_, Gq_;
  Eigen::VectorXd Gtail_;
  std::vector<Eigen::MatrixXd> GT_;
};

}  // namespace am_planning
