// Planner stage 3a: the path-search clearances tried from generous to tight, derived from the
// robot hull, and the corridor builders (one per clearance) shared by every plan() call.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "am_planning/planner/planner.h"

namespace am_planning {

std::vector<double> searchClearances(const RobotConfig& robot, const PlannerConfig& cfg, const JointVector& joints,
                                     double resolution) {
  const double first = cfg.corridor.inflation_radius;
  if (cfg.envelope == Envelope::kSphere) return {std::max(first, cfg.sphere_radius)};
  // The hull, level: its height, and its narrowest horizontal width over yaw (1 degree steps).
  const std::vector<Eigen::Vector3d> v = robotHullVerticesBody(robot, joints);
  double zlo = 1e9, zhi = -1e9;
  for (const auto& p : v) zlo = std::min(zlo, p.z()), zhi = std::max(zhi, p.z());
  double width = 1e9;
  for (int deg = 0; deg < 180; ++deg) {
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector2d n(-std::sin(a), std::cos(a));
    double lo = 1e9, hi = -1e9;
    for (const auto& p : v) {
      const double d = n.dot(p.head<2>());
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    width = std::min(width, hi - lo);
  }
  const double tight = cfg.min_search_clearance > 0.0
                           ? cfg.min_search_clearance
                           : std::max(0.5 * std::min(width, zhi - zlo) + cfg.safety_margin, resolution);
  std::vector<double> out = {first};
  for (double r = first - 0.05; r > tight + 1e-3; r -= 0.05) out.push_back(r);
  if (tight < first - 1e-3) out.push_back(tight);
  return out;
}

std::shared_ptr<const am_mapping::CorridorBuilder> CorridorBuilderSet::get(double clearance) const {
  const long key = std::lround(clearance * 1000.0);
  std::lock_guard<std::mutex> lock(mutex_);
  auto& b = builders_[key];
  if (!b) {
    am_mapping::CorridorConfig c = base_;
    c.inflation_radius = key / 1000.0;
    b = std::make_shared<const am_mapping::CorridorBuilder>(c);  // throws for an invalid config
  }
  return b;
}

}  // namespace am_planning
