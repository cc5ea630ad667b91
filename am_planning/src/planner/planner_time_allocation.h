// Planner stage 4a (private): the initial time allocation of the NLP's segments.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace am_planning::detail {

/// Per-segment durations (s) of a point moving along the polyline `pts` (start .. goal, at rest
/// at both ends) with a trapezoidal speed profile: speed <= v_max, |acceleration| <= a_max
/// along the path, and at each interior point a speed cap that falls with the turn angle phi,
/// v_max (1 + cos phi) / 2 (a full stop for a reversal). Forward/backward passes over the
/// points, then the exact time of each piece. pts.size() - 1 entries; a zero-length piece gets 0.
std::vector<double> trapezoidalSegmentTimes(const std::vector<Eigen::Vector3d>& pts, double v_max, double a_max);

}  // namespace am_planning::detail
