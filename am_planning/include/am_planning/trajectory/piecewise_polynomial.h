// Piecewise polynomials in local segment time. ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace am_planning {

/// One polynomial segment of a D-dimensional signal.
/// coeffs(d, k) multiplies tau^k, with tau in [0, duration] the local time (s).
struct PolynomialSegment {
  double duration{0.0};   ///< s, > 0
  Eigen::MatrixXd coeffs;  ///< D x (degree + 1), monomial basis in local time
};

/// A D-dimensional signal made of consecutive polynomial segments starting at t = 0.
/// Evaluation clamps t to [0, duration()], so the signal holds its end state after T.
class PiecewisePolynomial {
 public:
  PiecewisePolynomial() = default;
  explicit PiecewisePolynomial(std::vector<PolynomialSegment> segments);

  int dimension() const;
  int numSegments() const { return static_cast<int>(segments_.size()); }
  double duration() const;  ///< s, sum of the segment durations
  const std::vector<PolynomialSegment>& segments() const { return segments_; }

  /// Index of the segment that holds global time t and the local time in it.
  int locate(double t, double* local_t) const;

  /// Value (derivative = 0) or the given derivative at global time t (s).
  Eigen::VectorXd evaluate(double t, int derivative = 0) const;

  /// The same signal from global time t on, with t as its new zero (the segment holding t
  /// re-expanded there, exactly up to rounding). Throws std::invalid_argument unless
  /// 0 <= t < duration().
  PiecewisePolynomial tailFrom(double t) const;
  /// The same signal on [0, t] only: the segment holding t shortened to end there (no segment
  /// of zero length). Throws std::invalid_argument unless 0 < t <= duration().
  PiecewisePolynomial headTo(double t) const;
  /// This signal followed by `next` (same dimension; next's time zero at this one's end).
  PiecewisePolynomial followedBy(const PiecewisePolynomial& next) const;

 private:
  std::vector<PolynomialSegment> segments_;
  std::vector<double> start_times_;  ///< s, start time of each segment
};

/// k-th derivative of sum_j c_j tau^j at tau.
double evaluatePolynomial(const Eigen::Ref<const Eigen::RowVectorXd>& c, double tau, int derivative);

}  // namespace am_planning
