// Planner stage 4a: the initial time allocation from a trapezoidal speed profile along the
// corridor's waypoint polyline (slow at sharp turns), so the first NLP iterate is nearly feasible.
#include "planner_time_allocation.h"

#include <algorithm>
#include <cmath>

namespace am_planning::detail {

std::vector<double> trapezoidalSegmentTimes(const std::vector<Eigen::Vector3d>& pts, double v_max, double a_max) {
  const size_t n = pts.size() < 2 ? 0 : pts.size() - 1;
  std::vector<double> len(n), cap(n + 1, v_max);
  for (size_t i = 0; i < n; ++i) len[i] = (pts[i + 1] - pts[i]).norm();
  cap.front() = cap.back() = 0.0;
  for (size_t j = 1; j < n; ++j) {
    if (len[j - 1] < 1e-9 || len[j] < 1e-9) continue;
    const double c = std::clamp((pts[j] - pts[j - 1]).dot(pts[j + 1] - pts[j]) / (len[j - 1] * len[j]), -1.0, 1.0);
    cap[j] = v_max * 0.5 * (1.0 + c);
  }
  // Speeds at the points: reachable from the start (forward) and able to stop in time (backward).
  std::vector<double> v = cap;
  for (size_t i = 0; i < n; ++i) v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * a_max * len[i]));
  for (size_t i = n; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * a_max * len[i]));
  std::vector<double> t(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double a = v[i], b = v[i + 1], L = len[i];
    if (L < 1e-12) continue;
    // Peak speed of accelerate-then-decelerate over L, capped at v_max (then a cruise).
    const double peak = std::min(v_max, std::sqrt(0.5 * (a * a + b * b) + a_max * L));
    const double d_acc = (peak * peak - a * a) / (2.0 * a_max), d_dec = (peak * peak - b * b) / (2.0 * a_max);
    const double cruise = std::max(0.0, L - d_acc - d_dec);
    t[i] = (peak - a) / a_max + (peak - b) / a_max + (peak > 1e-12 ? cruise / peak : 0.0);
  }
  return t;
}

}  // namespace am_planning::detail
