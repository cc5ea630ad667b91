// Moving to look (RecedingHorizon::considerViewpoint): when no turn in place shows the unknown
// cell a plan first meets, a short straight move to a pose from which the sensor sees it.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "am_planning/online/receding_horizon.h"

namespace am_planning {

namespace {
/// s, the shortest rest-to-rest quintic over distance `d` within peak `rate` and `accel` (the
/// quintic's peaks: 1.875 d / T and 5.7735 d / T^2).
double quinticTime(double d, double rate, double accel) {
  return std::max(1.875 * d / rate, accel > 0.0 ? std::sqrt(5.7735 * d / accel) : 0.0);
}

/// A single-segment quintic from `from` to `to` over `T` (rate and acceleration 0 at both ends).
PolynomialSegment quinticSegment(const Eigen::VectorXd& from, const Eigen::VectorXd& to, double T) {
  PolynomialSegment s;
  s.duration = T;
  s.coeffs = Eigen::MatrixXd::Zero(from.size(), 6);
  s.coeffs.col(0) = from;
  const Eigen::VectorXd delta = to - from;
  s.coeffs.col(3) = 10.0 * delta / std::pow(T, 3);
  s.coeffs.col(4) = -15.0 * delta / std::pow(T, 4);
  s.coeffs.col(5) = 6.0 * delta / std::pow(T, 5);
  return s;
}

/// s, the duration of moveToLookTrajectory.
double moveTime(const StartState& start, const Eigen::Vector3d& position, double yaw_to, const DynamicLimits& limits) {
  const double d = (position - start.position).norm();
  return std::max({0.5, quinticTime(d, limits.v_max.minCoeff() / 1.001, limits.a_max.minCoeff() / 1.001),
                   quinticTime(std::abs(yaw_to - start.yaw), limits.yaw_rate_max / 1.001, 0.0)});
}
}  // namespace

CoupledTrajectory moveToLookTrajectory(const StartState& start, const Eigen::Vector3d& position, double yaw_to,
                                       const DynamicLimits& limits) {
  const double T = moveTime(start, position, yaw_to, limits);
  const Eigen::VectorXd yaw0 = Eigen::VectorXd::Constant(1, start.yaw), yaw1 = Eigen::VectorXd::Constant(1, yaw_to);
  // Joints held: a quintic of zero change (all signals of degree 5: the bridge refuses less).
  return CoupledTrajectory{PiecewisePolynomial({quinticSegment(start.position, position, T)}),
                           PiecewisePolynomial({quinticSegment(yaw0, yaw1, T)}),
                           PiecewisePolynomial({quinticSegment(start.joints, start.joints, T)})};
}

void RecedingHorizon::considerViewpoint(const StartState& start, const am_mapping::OccupancyMap& map,
                                        const DynamicLimits& limits, OnlineStep* step) const {
  if (config_.look_back_max_m <= 0.0 || config_.view.allRound()) return;
  const Eigen::Vector3d cell = step->commitment.contact_cell;
  for (const Eigen::Vector3d& seen : viewed_cells_)
    if ((seen - cell).norm() < 0.15) return;  // moved to look at it once: it stays unseen from there
  // Candidate poses: back from the cell (in the horizontal plane; straight back when it lies
  // below), obliquely back and sideways, in 0.3 m steps up to look_back_max_m, level, lower and
  // higher, each with the smallest turn that shows the cell; tried fastest first.
  const Eigen::Vector2d away = (start.position - cell).head<2>();
  const double base = away.norm() > 0.05 ? std::atan2(away.y(), away.x()) : start.yaw + M_PI;
  struct Pose {
    double T;
    Eigen::Vector3d position;
    double yaw;
  };
  std::vector<Pose> poses;
  for (double dist = 0.3; dist <= config_.look_back_max_m + 1e-9; dist += 0.3)
    for (const double side : {0.0, 0.25 * M_PI, -0.25 * M_PI, 0.5 * M_PI, -0.5 * M_PI})
      for (const double dz : {0.0, -0.3, 0.3}) {
        const Eigen::Vector3d p =
            start.position + Eigen::Vector3d(dist * std::cos(base + side), dist * std::sin(base + side), dz);
        double turn = 0.0;
        if (!lookTurn(p, start.yaw, cell, &turn)) continue;
        poses.push_back({moveTime(start, p, start.yaw + turn, limits), p, start.yaw + turn});
      }
  std::stable_sort(poses.begin(), poses.end(), [](const Pose& a, const Pose& b) { return a.T < b.T; });
  constexpr size_t kMaxChecks = 12;  // hull checks per replan (about 1 ms each)
  for (size_t i = 0; i < std::min(poses.size(), kMaxChecks); ++i) {
    const CoupledTrajectory move = moveToLookTrajectory(start, poses[i].position, poses[i].yaw, limits);
    Commitment moved = commitWhole(robot_, move, *map.blockedGrid(), config_.commit);
    if (!moved.whole_plan) continue;
    std::ostringstream why;
    why << "moving " << (poses[i].position - start.position).norm() << " m to (" << poses[i].position.transpose()
        << "), yaw " << poses[i].yaw << " rad, to look at unknown cell (" << cell.transpose()
        << ") that the plan meets and no turn shows; " << step->reason;
    moved.whole_plan = false;  // a look, not the plan to the goal
    moved.contact_cell = cell;
    step->commitment = std::move(moved);
    step->commit = step->look = step->look_from_elsewhere = true;
    step->reason = why.str();
    return;
  }
}

}  // namespace am_planning
