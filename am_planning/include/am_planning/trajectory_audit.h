// Independent checks of a planned trajectory, for the tools and the tests: limits sampled
// finely, start state, end state, goal, and the rotated robot hull against the obstacle
// boxes themselves (exact separating-axis test, not the corridor and not the voxels).
// ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "am_mapping/map_spec.h"
#include "am_planning/coupled_trajectory.h"
#include "am_planning/planner.h"

namespace am_planning {

/// True when the convex hull of `points` and the (yawed) box intersect with positive depth
/// (touching within `tolerance` m does not count). Separating-axis theorem over the box
/// normals, every plane through three hull points (a superset of the hull's faces) and the
/// cross products of hull point pairs with the box edges: exact for convex polytopes.
bool hullIntersectsBox(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box,
                       double tolerance = 1e-9);

/// World-frame vertices of the robot hull at one sampled state (full attitude).
std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const CoupledState& s);

struct TrajectoryAudit {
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
  int box_collisions{0};               ///< samples where the hull intersects a box
  double first_collision_t{-1.0};
  double path_length{0.0};
  bool limitsWithin(double tolerance_ratio) const {
    return max_velocity_ratio <= 1.0 + tolerance_ratio && max_acceleration_ratio <= 1.0 + tolerance_ratio &&
           max_yaw_rate_ratio <= 1.0 + tolerance_ratio && max_joint_rate_ratio <= 1.0 + tolerance_ratio &&
           max_joint_limit_excess <= 1e-6;
  }
};

/// Samples traj every dt from 0 to T inclusive.
TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const std::vector<am_mapping::BoxObstacle>& boxes,
                                double dt);

}  // namespace am_planning
