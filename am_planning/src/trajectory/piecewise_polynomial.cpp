#include "am_planning/trajectory/piecewise_polynomial.h"

#include <algorithm>
#include <stdexcept>

namespace am_planning {

PiecewisePolynomial::PiecewisePolynomial(std::vector<PolynomialSegment> segments)
    : segments_(std::move(segments)) {
  double t = 0.0;
  for (const auto& s : segments_) {
    if (!(s.duration > 0.0)) throw std::invalid_argument("PiecewisePolynomial: segment duration must be > 0");
    if (s.coeffs.rows() != segments_.front().coeffs.rows())
      throw std::invalid_argument("PiecewisePolynomial: segments differ in dimension");
    start_times_.push_back(t);
    t += s.duration;
  }
}

int PiecewisePolynomial::dimension() const {
  return segments_.empty() ? 0 : static_cast<int>(segments_.front().coeffs.rows());
}

double PiecewisePolynomial::duration() const {
  return segments_.empty() ? 0.0 : start_times_.back() + segments_.back().duration;
}

int PiecewisePolynomial::locate(double t, double* local_t) const {
  if (segments_.empty()) throw std::logic_error("PiecewisePolynomial: empty");
  const double clamped = std::clamp(t, 0.0, duration());
  auto it = std::upper_bound(start_times_.begin(), start_times_.end(), clamped);
  int i = static_cast<int>(it - start_times_.begin()) - 1;
  i = std::clamp(i, 0, numSegments() - 1);
  *local_t = std::min(clamped - start_times_[i], segments_[i].duration);
  return i;
}

Eigen::VectorXd PiecewisePolynomial::evaluate(double t, int derivative) const {
  double tau = 0.0;
  const int i = locate(t, &tau);
  // Past the end the signal holds still: derivatives vanish.
  if (derivative > 0 && t > duration()) return Eigen::VectorXd::Zero(dimension());
  const Eigen::MatrixXd& c = segments_[i].coeffs;
  Eigen::VectorXd out(c.rows());
  for (int d = 0; d < c.rows(); ++d) out(d) = evaluatePolynomial(c.row(d), tau, derivative);
  return out;
}

PiecewisePolynomial PiecewisePolynomial::tailFrom(double t) const {
  if (!(t >= 0.0 && t < duration())) throw std::invalid_argument("PiecewisePolynomial::tailFrom: t outside [0, T)");
  double tau = 0.0;
  int i = locate(t, &tau);
  if (tau >= segments_[i].duration) {  // exactly at a boundary: the next segment starts there
    ++i;
    tau = 0.0;
  }
  std::vector<PolynomialSegment> out(segments_.begin() + i, segments_.end());
  PolynomialSegment& first = out.front();
  const Eigen::MatrixXd c = first.coeffs;
  double factorial = 1.0;  // Taylor expansion at tau: c'_k = p^(k)(tau) / k!
  for (int k = 0; k < c.cols(); ++k) {
    if (k > 0) factorial *= k;
    for (int d = 0; d < c.rows(); ++d) first.coeffs(d, k) = evaluatePolynomial(c.row(d), tau, k) / factorial;
  }
  first.duration -= tau;
  return PiecewisePolynomial(std::move(out));
}

PiecewisePolynomial PiecewisePolynomial::headTo(double t) const {
  if (!(t > 0.0 && t <= duration())) throw std::invalid_argument("PiecewisePolynomial::headTo: t outside (0, T]");
  std::vector<PolynomialSegment> out;
  for (std::size_t i = 0; i < segments_.size() && start_times_[i] < t; ++i) {
    out.push_back(segments_[i]);
    out.back().duration = std::min(segments_[i].duration, t - start_times_[i]);
  }
  return PiecewisePolynomial(std::move(out));
}

PiecewisePolynomial PiecewisePolynomial::followedBy(const PiecewisePolynomial& next) const {
  if (!segments_.empty() && !next.segments_.empty() && dimension() != next.dimension())
    throw std::invalid_argument("PiecewisePolynomial::followedBy: dimensions differ");
  std::vector<PolynomialSegment> out = segments_;
  out.insert(out.end(), next.segments_.begin(), next.segments_.end());
  return PiecewisePolynomial(std::move(out));
}

double evaluatePolynomial(const Eigen::Ref<const Eigen::RowVectorXd>& c, double tau, int derivative) {
  // Horner on the differentiated coefficients: d^k/dtau^k tau^j = j!/(j-k)! tau^(j-k).
  double value = 0.0;
  for (int j = static_cast<int>(c.size()) - 1; j >= derivative; --j) {
    double factor = 1.0;
    for (int m = 0; m < derivative; ++m) factor *= static_cast<double>(j - m);
    value = value * tau + factor * c(j);
  }
  return value;
}

}  // namespace am_planning
