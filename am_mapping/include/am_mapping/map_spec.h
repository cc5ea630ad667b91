// What a map is built from: bounds, resolution, solid boxes and/or an OctoMap file.
// ROS-free; Eigen only. Units: metres, radians.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace am_mapping {

/// A solid box [min, max] per axis, optionally rotated by `yaw` (rad) about its own
/// vertical centre axis (the axis through the centre of the unrotated box, along +z).
struct BoxObstacle {
  Eigen::Vector3d min{Eigen::Vector3d::Zero()};  ///< m
  Eigen::Vector3d max{Eigen::Vector3d::Zero()};  ///< m
  double yaw{0.0};                               ///< rad

  /// True when p (m, map frame) lies inside the (rotated) box, grown by `margin` (m).
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;
};

struct MapSpec {
  Eigen::Vector3d bounds_min{-2.5, -3.5, -0.5};  ///< m
  Eigen::Vector3d bounds_max{2.5, 3.5, 3.0};     ///< m
  double resolution{0.1};                        ///< m, voxel edge
  std::vector<BoxObstacle> boxes;
  std::string octomap_file;  ///< absolute path of a .bt file, empty for none
  /// Space the .bt file never observed (no node in its tree), inside the bounds: free (false,
  /// the default: the planner may fly through it, so routes stay open where the sensor never
  /// looked, at the risk of an unseen obstacle) or occupied (true: only observed free space
  /// is used; safe, but routes through unobserved gaps are refused). Boxes have no unknown.
  bool unknown_occupied{false};

  /// Empty when valid, else the reason.
  std::string validate() const;
};

}  // namespace am_mapping
