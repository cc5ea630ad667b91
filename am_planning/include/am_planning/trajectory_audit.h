// The exact audit of a planned trajectory: limits and joint angles sampled densely, start
// state, end state, goal, and the robot hull rotated by the full attitude against the true
// obstacle geometry: the boxes themselves when they are known (exact separating-axis test,
// not the corridor) and the occupied voxels of the map always (the same test, voxel cubes).
// CoupledPlanner::plan() gates every success on it; the tools and the tests use it too.
// ROS-free; Eigen + am_mapping core. Units: metres, radians, seconds.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "am_mapping/map_spec.h"
#include "am_mapping/occupancy_map.h"
#include "am_planning/coupled_trajectory.h"
#include "am_planning/planner.h"

namespace am_planning {

/// Signed separation between a convex hull (of points) and boxes of one orientation (yaw
/// about z; voxels are yaw 0). The candidate axes of the separating-axis theorem are built
/// once per hull: the box normals, the normal of every plane through three hull points (a
/// superset of the hull's faces), the cross products of hull point pairs with the box edges,
/// and, for flat hulls, the in-plane normals of the hull edges. separation() is the largest
/// gap between the projections over those axes: > 0 means apart, and it is then a lower
/// bound of the distance; <= 0 means the convex sets intersect, and -separation() is the
/// penetration depth along the least-penetrating candidate axis. Exact for convex polytopes.
class HullSeparation {
 public:
  HullSeparation(const std::vector<Eigen::Vector3d>& hull_points, double box_yaw);
  /// Separation (m) from the box of this orientation with `centre` and `half` extents (its
  /// own axes). Stops early, returning a value >= `stop_above`, once an axis shows a gap of
  /// at least `stop_above` (for callers that only need to know whether it is smaller).
  double separation(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double stop_above = 1e300) const;

 private:
  Eigen::Matrix3d R_W_Box_;          // columns: the box axes in the world frame
  std::vector<Eigen::Vector3d> axes_;  // unit candidate axes (world frame)
  std::vector<double> lo_, hi_;        // projections of the hull on each axis
};

/// Separation (m) of the convex hull of `points` and the (yawed) box; see HullSeparation.
double hullBoxSeparation(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box);
/// True when the convex hull of `points` and the (yawed) box intersect with a depth above
/// `tolerance` m (touching within it does not count).
bool hullIntersectsBox(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box,
                       double tolerance = 1e-9);

/// Separation (m) of the convex hull of `points` from the occupied voxels of `map` (cells of
/// map.occupancyGrid()), exact, or a value >= `bound` when none is closer than `bound`;
/// *where (optional) gets the centre of the closest voxel.
double hullMapSeparation(const std::vector<Eigen::Vector3d>& points, const am_mapping::OccupancyMap& map,
                         double bound = TrajectoryAudit::kSeparationCap, Eigen::Vector3d* where = nullptr);

/// World-frame vertices of the robot hull at one sampled state (full attitude).
std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const CoupledState& s);

/// What the audit checks against: the exact boxes (may be empty) and, when `map` is set, its
/// occupied voxels (cells of map->occupancyGrid(), i.e. inside the map bounds).
struct AuditGeometry {
  std::vector<am_mapping::BoxObstacle> boxes;
  const am_mapping::OccupancyMap* map{nullptr};
};

/// Samples the trajectory every dt from 0 to T inclusive. The separations are capped at
/// kSeparationCap (obstacles farther away are not measured exactly).
TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const AuditGeometry& geometry, double dt);
/// The same against boxes only (no voxels).
TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const std::vector<am_mapping::BoxObstacle>& boxes,
                                double dt);

}  // namespace am_planning
