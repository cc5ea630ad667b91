// The map-change guard of the planning nodelet, ROS-free: does the remaining part of a
// trajectory still clear the (changed) map, and a braking trajectory to rest within the
// limits when it does not and no replan can take over. Eigen + the am_mapping core only.
#pragma once

#include <Eigen/Core>
#include <functional>

#include "am_mapping/occupancy_map.h"
#include "am_planning/model/plan_request.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

struct MapCollision {
  bool collides{false};
  double t{0.0};  ///< s (trajectory time) of the first sample in contact
  Eigen::Vector3d voxel{Eigen::Vector3d::Zero()};  ///< m, centre of an occupied voxel touched then
};

/// The first sample of `traj` in [t_from, t_to] (every dt, and t_to) at which the robot hull
/// (body vertices, shoulder, elbow, end-effector; full attitude) intersects an occupied voxel
/// of `map`, each voxel grown by `margin` m per side (covers the motion between samples:
/// margin >= v_max dt / 2). With margin > 0 the samples may be up to 4 dt apart while no hull
/// vertex moves more than margin / 2 between two of them (turns in place, slow starts and
/// stops); a hit is then looked for again every dt, so the time is that of the dt samples.
/// Exact hull-vs-box test per voxel (hullIntersectsBox). When the map's geometry is exact (OccupancyMap::exactGeometry) against its boxes instead, each grown
/// by `margin` (`voxel` then gets the grown box's point nearest to the first hull vertex).
MapCollision firstMapCollision(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                               const am_mapping::OccupancyMap& map, double dt = 0.02, double margin = 0.03);

/// The same test against any voxel predicate: `blocked(centre)` for the voxel centres (m) of
/// a grid of edge `resolution` (m) aligned with the OcTree (cells [k res, (k + 1) res)).
/// Blocked cells for which `unmargined(centre)` holds are tested as the cell itself, not grown
/// by `margin` (e.g. the cells beyond the map bounds: a geofence, not a surface); null: none.
MapCollision firstContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                          double resolution, const std::function<bool(const Eigen::Vector3d&)>& blocked,
                          double dt = 0.02, double margin = 0.03,
                          const std::function<bool(const Eigen::Vector3d&)>& unmargined = nullptr);

/// firstContact() on a dense grid: its blocked cells grown by `margin`, the cells beyond it
/// blocked and not grown; the same result, read straight from the cells (no predicate calls).
MapCollision firstGridContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                              const am_mapping::VoxelGrid& grid, double dt, double margin);

/// A trajectory from state `s` (position, velocity, acceleration, yaw, yaw rate, joints,
/// joint rates; its t is ignored) to rest: each velocity and rate goes to zero along a cubic
/// with zero end slope (position, yaw and joints quartic), continuous in position, velocity
/// and acceleration at the start. The duration is the shortest (in 5 % steps from the
/// analytic bound) keeping |a| <= a_max and every rate within its limit per axis.
CoupledTrajectory brakingTrajectory(const CoupledState& s, const DynamicLimits& limits);

}  // namespace am_planning
