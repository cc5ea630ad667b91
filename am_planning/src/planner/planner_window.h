// Planner stage 4c (private): the windows of a windowed solve and the assembly of their kept
// segments into one trajectory (see PlannerConfig::window_segments).
#pragma once

#include <functional>
#include <vector>

#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning::detail {

/// One window: segments [first, first + count) of the corridor, of which the first `keep`
/// are kept. Only the last window (last == true) reaches the end-effector goal.
struct SolveWindow {
  int first{0};
  int count{0};
  int keep{0};
  bool last{false};
};

/// Whether a look-ahead may end at rest at interior waypoint j (which joins segments j and j+1).
using RestTest = std::function<bool(int j)>;

/// The windows over n segments: each of `size` segments, `stride` after the previous, the last
/// one ending at segment n and keeping all of its segments. One window over all n when
/// size == 0 or n <= size. With rest_ok, a window whose end waypoint fails it is made up to
/// two segments longer, else shorter (keeping at least one look-ahead segment), else it runs to
/// the goal. Throws std::invalid_argument unless n >= 1 and, for size > 0, 1 <= stride < size.
std::vector<SolveWindow> solveWindows(int n, int size, int stride, const RestTest& rest_ok = nullptr);

/// The unweighted cost terms of eq. 20a of a trajectory: integrals of |x'''|^2, psi'^2 and
/// |theta'|^2 over time, by 5-point Gauss-Legendre per segment (exact up to position degree 7
/// and yaw / joint degree 5). For an assembled windowed result, whose terms no single NLP has.
struct TrajectoryCosts {
  double x{0.0}, psi{0.0}, theta{0.0};
};
TrajectoryCosts trajectoryCosts(const CoupledTrajectory& traj);

/// The flat outputs at the end of segment i of `traj`: the waypoint it shares with segment i + 1.
struct SegmentEnd {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< m
  double yaw{0.0};                                    ///< rad
  JointVector joints;                                 ///< rad
};
SegmentEnd segmentEnd(const CoupledTrajectory& traj, int i);

/// Appends the first `count` segments of every channel of `from` to `to` (to's time goes on).
void appendSegments(const CoupledTrajectory& from, int count, CoupledTrajectory* to);

}  // namespace am_planning::detail
