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
  /// Euclidean distance (m) from p to the (rotated) box; 0 inside.
  double distance(const Eigen::Vector3d& p) const;
  /// True when the axis-aligned box [lo, hi] (m) and this (rotated) box overlap by more than
  /// `depth` (m) along every separating axis, i.e. share a volume (touching faces do not
  /// count). Exact: the boxes share the vertical axis, so the test is the z interval plus the
  /// 2-D separating-axis test of two rectangles (the four edge normals).
  bool overlapsAlignedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double depth = 1e-9) const;
  /// Half extents (m) of the world-axis-aligned bounding box of the (rotated) box.
  Eigen::Vector3d alignedHalfExtents() const;
  /// The point of the (rotated) box nearest to p (p itself inside).
  Eigen::Vector3d closestPoint(const Eigen::Vector3d& p) const;
  /// The eight corners (m, map frame) of the (rotated) box.
  std::vector<Eigen::Vector3d> corners() const;
  /// The outward unit normals of its six faces (map frame).
  std::vector<Eigen::Vector3d> faceNormals() const;
  /// Empty when the box is usable (finite, min < max per axis), else why not.
  std::string validate() const;
};

/// The cells k (global index, cell k spans [k res, (k + 1) res)) that overlap the interval
/// [lo, hi] (m) by more than `depth`: k in [*first, *last] (empty when *first > *last).
void overlappingCells(double lo, double hi, double res, int* first, int* last, double depth = 1e-9);

struct MapSpec {
  Eigen::Vector3d bounds_min{-2.5, -3.5, -0.5};  ///< m
  Eigen::Vector3d bounds_max{2.5, 3.5, 3.0};     ///< m
  double resolution{0.1};                        ///< m, voxel edge
  std::vector<BoxObstacle> boxes;
  std::string octomap_file;  ///< absolute path of a .bt file, empty for none
  /// Largest map (bounds / resolution, voxels) accepted: its dense grids take a byte each.
  static constexpr double kMaxVoxels = 4e8;
  /// Space the .bt file never observed (no node in its tree), inside the bounds: free (false,
  /// the default: the planner may fly through it, so routes stay open where the sensor never
  /// looked, at the risk of an unseen obstacle) or occupied (true: only observed free space
  /// is used; safe, but routes through unobserved gaps are refused). Boxes have no unknown.
  bool unknown_occupied{false};

  /// Empty when valid, else the reason.
  std::string validate() const;
};

}  // namespace am_mapping
