// The planner's obstacle queries outside the NLP (request checks, end pose, pre-approach):
// against the boxes themselves when they are the map's whole geometry
// (OccupancyMap::exactGeometry, issue 19), else against the occupied voxels.
#include <algorithm>

#include "am_planning/safety/trajectory_audit.h"
#include "planner_internal.h"

namespace am_planning::detail {

bool occupiedAt(const am_mapping::OccupancyMap& map, const Eigen::Vector3d& p) {
  if (!map.exactGeometry()) return map.isOccupied(p);
  return std::any_of(map.boxes().begin(), map.boxes().end(), [&](const am_mapping::BoxObstacle& b) { return b.contains(p); });
}

double obstacleDistance(const am_mapping::OccupancyMap& map, const Eigen::Vector3d& p, double cap) {
  if (!map.exactGeometry()) return map.distanceToObstacle(p, cap);
  double d = cap;
  for (const auto& b : map.boxes()) d = std::min(d, b.distance(p));
  return d;
}

bool hullMeetsObstacle(const am_mapping::OccupancyMap& map, const RobotConfig& robot, const Eigen::Vector3d& x,
                       const Eigen::Matrix3d& R, const JointVector& theta, Eigen::Vector3d* where) {
  if (!map.exactGeometry()) {
    for (const auto& p : hullProbePoints(robot, x, R, theta, 0.5 * map.resolution()))
      if (map.isOccupied(p)) {
        *where = p;
        return true;
      }
    return false;
  }
  std::vector<Eigen::Vector3d> hull;
  for (const auto& v : robotHullVerticesBody(robot, theta)) hull.push_back(x + R * v);
  Eigen::Vector3d lo = hull.front(), hi = hull.front();
  for (const auto& p : hull) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& b : map.boxes()) {
    const Eigen::Vector3d c = 0.5 * (b.min + b.max), e = b.alignedHalfExtents();
    if (((c - e).array() > hi.array()).any() || ((c + e).array() < lo.array()).any()) continue;  // bounding boxes apart
    if (hullBoxSeparation(hull, b) < 0.0) {
      *where = b.closestPoint(0.5 * (lo + hi));
      return true;
    }
  }
  return false;
}

}  // namespace am_planning::detail
