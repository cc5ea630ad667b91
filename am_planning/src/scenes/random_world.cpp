// Seeded random box worlds and the exact safety verdict (see random_world.h).
#include "am_planning/scenes/random_world.h"

#include <cmath>
#include <random>

#include "am_planning/safety/trajectory_audit.h"

namespace am_planning {

RandomWorld makeRandomWorld(uint32_t seed, const RobotConfig& robot, const RandomWorldConfig& cfg) {
  RandomWorld w;
  w.seed = seed;
  std::mt19937 rng(seed * 2654435761u + 17u);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * u01(rng); };
  am_mapping::MapSpec& spec = w.map;  // default bounds: the paper's S2 map, 0.1 m voxels
  const Eigen::Vector3d lo = spec.bounds_min, hi = spec.bounds_max;
  const int nb = cfg.min_boxes + static_cast<int>(rng() % static_cast<uint32_t>(cfg.max_boxes - cfg.min_boxes + 1));
  for (int b = 0; b < nb; ++b) {
    const Eigen::Vector2d c(uni(lo.x() + 0.3, hi.x() - 0.3), uni(lo.y() + 0.3, hi.y() - 0.3));
    const Eigen::Vector2d h(0.5 * uni(cfg.min_box_size, cfg.max_box_size), 0.5 * uni(cfg.min_box_size, cfg.max_box_size));
    // Most boxes stand on the floor (as the paper's); some float (shelves, beams).
    const bool floating = u01(rng) < 0.25;
    const double z0 = floating ? uni(0.2, 1.6) : lo.z() - 0.1;
    const double z1 = floating ? z0 + uni(0.1, 0.6) : uni(0.3, 2.4);
    am_mapping::BoxObstacle box;
    box.min = Eigen::Vector3d(c.x() - h.x(), c.y() - h.y(), z0);
    box.max = Eigen::Vector3d(c.x() + h.x(), c.y() + h.y(), z1);
    box.yaw = u01(rng) < cfg.yawed_fraction ? uni(-M_PI / 2, M_PI / 2) : 0.0;
    spec.boxes.push_back(box);
  }
  auto farFromBoxes = [&](const Eigen::Vector3d& p, double clearance) {
    for (const auto& b : spec.boxes)
      if (b.distance(p) < clearance) return false;
    return true;
  };
  // Start: level, at rest, hull free of every box by start_clearance and inside the bounds.
  PlanRequest& req = w.request;
  bool start_ok = false;
  for (int k = 0; k < cfg.max_draws && !start_ok; ++k) {
    req.start = StartState();
    req.start.position = Eigen::Vector3d(uni(lo.x() + 0.5, hi.x() - 0.5), uni(lo.y() + 0.5, hi.y() - 0.5), uni(0.4, 2.4));
    req.start.yaw = uni(-M_PI, M_PI);
    req.start.joints = Eigen::Vector2d(uni(0.5, 1.4), uni(-0.9, 0.3));
    const Eigen::Matrix3d R = attitudeFromFlatOutputs(Eigen::Vector3d::Zero(), req.start.yaw);
    std::vector<Eigen::Vector3d> hull;
    for (const auto& v : robotHullVerticesBody(robot, req.start.joints)) hull.push_back(req.start.position + R * v);
    start_ok = true;
    for (const auto& p : hull)
      if ((p.array() < lo.array() + 0.05).any() || (p.array() > hi.array() - 0.05).any()) start_ok = false;
    for (const auto& b : spec.boxes)
      if (start_ok && hullBoxSeparation(hull, b) < cfg.start_clearance) start_ok = false;
  }
  // Goal: an end-effector point clear of the boxes, at least 1 m from the start.
  bool goal_ok = false;
  for (int k = 0; k < cfg.max_draws && !goal_ok; ++k) {
    req.goal = EeGoal();
    req.goal.position = Eigen::Vector3d(uni(lo.x() + 0.4, hi.x() - 0.4), uni(lo.y() + 0.4, hi.y() - 0.4), uni(0.3, 2.4));
    goal_ok = farFromBoxes(req.goal.position, cfg.goal_clearance) && (req.goal.position - req.start.position).norm() > 1.0;
  }
  const int mode = static_cast<int>(seed % 3);
  const double az = uni(-M_PI, M_PI), el = uni(-0.6, 0.3);
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  if (mode == 1) {
    req.goal.mode = DirectionMode::kFixed;
    req.goal.direction = dir;
  } else if (mode == 2) {
    req.goal.mode = DirectionMode::kRange;
    req.goal.direction_min = (dir.array() - 0.15).max(-1.0).matrix();
    req.goal.direction_max = (dir.array() + 0.15).min(1.0).matrix();
  }
  w.valid = start_ok && goal_ok;
  return w;
}

SafetyVerdict judgePlan(const RobotConfig& robot, const PlannerConfig& config, const RandomWorld& world,
                        const am_mapping::OccupancyMap& map, const PlanResult& result, double dt) {
  SafetyVerdict v;
  v.success = result.ok();
  if (!v.success) return v;
  AuditGeometry geo;
  geo.boxes = world.map.boxes;
  // The boxes are the truth; their voxels too only where the map holds more than the boxes
  // (the planner then works against the voxels as well, issue 19).
  geo.map = map.exactGeometry() ? nullptr : &map;
  const TrajectoryAudit a = auditTrajectory(robot, config.limits, world.request, result.trajectory, geo, dt);
  v.min_box_separation_m = a.min_box_separation_m;
  v.min_voxel_separation_m = a.min_voxel_separation_m;
  v.audit_violation = a.firstViolation();
  v.unsafe = a.box_collisions > 0 || a.voxel_collisions > 0 || a.min_box_separation_m < 0.0 ||
             a.min_voxel_separation_m < 0.0 || a.max_bounds_excess > 1e-6;
  return v;
}

}  // namespace am_planning
