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
#include "am_planning/model/plan_request.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

/// Tolerances of TrajectoryAudit::firstViolation() (the pass/fail rule of the audit).
struct AuditTolerances {
  double limit_ratio{0.01};       ///< relative excess allowed on v, a, yaw rate, joint rates
  double joint_limit_rad{1e-6};   ///< rad beyond the joint limits
  double start_error{1e-6};       ///< largest deviation of the t = 0 state from the start state
  double end_rate{1e-5};          ///< largest |v|, |a|, |yaw'|, |theta'| at t = T
  double ee_position_m{1e-4};     ///< m, |x_e(T) - x_ed|
  double ee_direction_deg{0.05};  ///< deg, fixed direction mode
  double ee_range_excess{1e-4};   ///< direction components outside the range (range mode)
  double separation_m{0.0};       ///< m, smallest hull separation allowed to every box and voxel
};

/// Result of the exact audit (am_planning/safety/trajectory_audit.h): the trajectory sampled every
/// `dt` from 0 to T inclusive against the limits, the start and goal, and the rotated hull
/// against the true geometry (boxes, occupied voxels). Separations are signed (m): > 0 apart
/// (a lower bound of the distance), < 0 penetration depth; capped at kSeparationCap.
struct TrajectoryAudit {
  static constexpr double kSeparationCap = 0.2;  ///< m (larger separations are reported as this)
  double dt{0.0};                      ///< s, sampling step
  int samples{0};
  double max_velocity_ratio{0.0};      ///< max_t,axis |v| / v_max
  double max_acceleration_ratio{0.0};
  double max_yaw_rate_ratio{0.0};
  double max_joint_rate_ratio{0.0};
  double max_joint_limit_excess{0.0};  ///< rad beyond the joint limits (0 when inside)
  double start_error{0.0};             ///< largest deviation of the t=0 state from the start state
  double end_rate{0.0};                ///< largest |v|, |a|, |yaw'|, |theta'| at t = T
  double ee_position_error{0.0};       ///< m, |x_e(T) - x_ed|
  double ee_direction_error_deg{0.0};  ///< deg between a_e(T) and a_ed (fixed mode)
  double ee_direction_range_excess{0.0};  ///< largest component outside the range (range mode)
  int boxes_checked{0};                ///< exact boxes audited against
  bool voxels_checked{false};          ///< occupied voxels audited against
  int box_collisions{0};               ///< samples where the hull intersects a box
  double first_collision_t{-1.0};      ///< s, first such sample (-1: none)
  int voxel_collisions{0};             ///< samples where the hull intersects an occupied voxel
  double first_voxel_collision_t{-1.0};
  double min_box_separation_m{kSeparationCap};    ///< smallest hull-box separation
  double min_box_separation_t{-1.0};              ///< s, where it occurs
  double min_voxel_separation_m{kSeparationCap};  ///< smallest hull-voxel separation
  double min_voxel_separation_t{-1.0};
  Eigen::Vector3d min_voxel_separation_at{Eigen::Vector3d::Zero()};  ///< m, centre of that voxel
  double max_bounds_excess{-1e300};    ///< m, largest excursion of the hull beyond the map bounds (< 0: inside)
  double path_length{0.0};             ///< m, multirotor path
  bool limitsWithin(double tolerance_ratio) const {
    return max_velocity_ratio <= 1.0 + tolerance_ratio && max_acceleration_ratio <= 1.0 + tolerance_ratio &&
           max_yaw_rate_ratio <= 1.0 + tolerance_ratio && max_joint_rate_ratio <= 1.0 + tolerance_ratio &&
           max_joint_limit_excess <= 1e-6;
  }
  /// Empty when every check passes, else the first violation found, naming the check, where
  /// (time) and by how much.
  std::string firstViolation(const AuditTolerances& tol = AuditTolerances()) const;
  bool passed(const AuditTolerances& tol = AuditTolerances()) const { return firstViolation(tol).empty(); }
};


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

/// How the audit visits its instants: every one, or (boxes only; the same result, fewer
/// instants) in groups that a bound on the motion around their middle instant rules out
/// (trajectory/motion_bound.h). With voxels every instant is visited either way.
enum class AuditSampling { kBounded, kEverySample };

/// Samples the trajectory every dt from 0 to T inclusive. The separations are capped at
/// kSeparationCap (obstacles farther away are not measured exactly).
TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const AuditGeometry& geometry, double dt,
                                AuditSampling sampling = AuditSampling::kBounded);
/// The same against boxes only (no voxels).
TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const std::vector<am_mapping::BoxObstacle>& boxes,
                                double dt);

}  // namespace am_planning
