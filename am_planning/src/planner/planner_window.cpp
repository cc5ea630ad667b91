// Planner stage 4c: the windows of a windowed solve (which segments each NLP covers and keeps)
// and the assembly of the kept segments. The window solves themselves run in planner_solve.cpp.
#include "planner_window.h"

#include <stdexcept>
#include <string>

namespace am_planning::detail {

std::vector<SolveWindow> solveWindows(int n, int size, int stride, const RestTest& rest_ok) {
  if (n < 1) throw std::invalid_argument("solveWindows: no segments");
  if (size > 0 && (stride < 1 || stride >= size))
    throw std::invalid_argument("solveWindows: stride " + std::to_string(stride) + " not in [1, " + std::to_string(size) + ")");
  std::vector<SolveWindow> out;
  if (size <= 0 || n <= size) return {SolveWindow{0, n, n, true}};
  for (int first = 0;; first += stride) {
    // End (exclusive) of this window: the nominal one, else longer, else shorter.
    int end = first + size;
    if (end < n && rest_ok && !rest_ok(end - 1)) {
      int found = -1;
      for (int e : {end + 1, end + 2}) {
        if (e >= n || rest_ok(e - 1)) {
          found = e;
          break;
        }
      }
      for (int e = end - 1; found < 0 && e > first + stride; --e)
        if (rest_ok(e - 1)) found = e;
      end = found < 0 ? n : found;
    }
    if (end >= n) {
      out.push_back({first, n - first, n - first, true});
      return out;
    }
    out.push_back({first, end - first, stride, false});
  }
}

namespace {
void appendChannel(const PiecewisePolynomial& from, int count, PiecewisePolynomial* to) {
  if (count < 0 || count > from.numSegments()) throw std::invalid_argument("appendSegments: segment count out of range");
  std::vector<PolynomialSegment> segs = to->segments();
  segs.insert(segs.end(), from.segments().begin(), from.segments().begin() + count);
  *to = PiecewisePolynomial(std::move(segs));
}
}  // namespace

namespace {
/// integral over every segment of |d^k/dt^k signal|^2 dt.
double squaredDerivativeIntegral(const PiecewisePolynomial& p, int k) {
  // 5-point Gauss-Legendre nodes and weights on [-1, 1].
  static const double node[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static const double weight[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                   0.2369268850561891};
  double sum = 0.0;
  for (const PolynomialSegment& s : p.segments())
    for (int q = 0; q < 5; ++q) {
      const double tau = 0.5 * s.duration * (1.0 + node[q]);
      for (int d = 0; d < s.coeffs.rows(); ++d) {
        const double v = evaluatePolynomial(s.coeffs.row(d), tau, k);
        sum += 0.5 * s.duration * weight[q] * v * v;
      }
    }
  return sum;
}
}  // namespace

TrajectoryCosts trajectoryCosts(const CoupledTrajectory& traj) {
  return {squaredDerivativeIntegral(traj.position, 3), squaredDerivativeIntegral(traj.yaw, 1),
          squaredDerivativeIntegral(traj.joints, 1)};
}

SegmentEnd segmentEnd(const CoupledTrajectory& traj, int i) {
  const PolynomialSegment& p = traj.position.segments().at(static_cast<size_t>(i));
  const PolynomialSegment& y = traj.yaw.segments().at(static_cast<size_t>(i));
  const PolynomialSegment& j = traj.joints.segments().at(static_cast<size_t>(i));
  SegmentEnd e;
  for (int d = 0; d < 3; ++d) e.position(d) = evaluatePolynomial(p.coeffs.row(d), p.duration, 0);
  e.yaw = evaluatePolynomial(y.coeffs.row(0), y.duration, 0);
  e.joints.resize(j.coeffs.rows());
  for (int d = 0; d < e.joints.size(); ++d) e.joints(d) = evaluatePolynomial(j.coeffs.row(d), j.duration, 0);
  return e;
}

void appendSegments(const CoupledTrajectory& from, int count, CoupledTrajectory* to) {
  appendChannel(from.position, count, &to->position);
  appendChannel(from.yaw, count, &to->yaw);
  appendChannel(from.joints, count, &to->joints);
}

}  // namespace am_planning::detail
