// CorridorBuilder internals (private to src/core, not installed), shared by its two files:
// corridor_builder.cpp (checks, path search, decomposition along the path, certification) and
// corridor_grow.cpp (one polyhedron around one path segment).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "am_mapping/map_spec.h"
#include "am_mapping/polyhedron.h"
#include "am_mapping/voxel_grid.h"

namespace am_mapping::detail {

/// "(x, y, z)" with three decimals, for the reasons (corridor_builder.cpp).
std::string fmt(const Eigen::Vector3d& p);

/// The point of segment a-b nearest to q.
Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& q);
/// Closest point of conv(pts) to q (Frank-Wolfe with exact line search; the result only
/// steers a plane normal, the plane itself is then checked exactly) (corridor_grow.cpp).
Eigen::Vector3d closestOnHull(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q);
/// The box [lo, hi] a polyhedron is clipped to: box_half around the segment a-b and the keep
/// points, within the map bounds [bmin, bmax] (corridor_grow.cpp).
void localBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
              double box_half, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax, Eigen::Vector3d* lo,
              Eigen::Vector3d* hi);

/// Where growing one polyhedron starts: the seeds (a, b and the keep points), the local box
/// [lo, hi] (localBox) and the polyhedron as that box.
struct GrowStart {
  std::vector<Eigen::Vector3d> seeds;
  Eigen::Vector3d lo, hi;
  Polyhedron poly;
};
/// Fills *g; empty reason, or why a seed is not keep_margin inside the box (corridor_grow.cpp).
std::string startGrowing(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                         double box_half, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax, double keep_margin,
                         GrowStart* g);

/// One polyhedron around segment a-b that also contains `keep`, clipped to a box of half-size
/// box_half around them and to the map bounds [bmin, bmax]; a-b and `keep` stay keep_margin
/// inside it. Empty reason on success (corridor_grow.cpp).
std::string growPolyhedron(const VoxelGrid& surface, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                           double box_half, double keep_margin, Polyhedron* out);
/// The cells of `grid`'s extent whose centre lies within `radius` (m) of one of the boxes: the
/// search grid of exact geometry (inflate() grows the boxes' conservative voxels instead)
/// (corridor_grow_boxes.cpp).
VoxelGrid inflateBoxes(const VoxelGrid& grid, const std::vector<BoxObstacle>& boxes, double radius);
/// The same against exact obstacle boxes instead of voxels (corridor_grow_boxes.cpp): every
/// box that reaches into the local box is cut off by a plane that leaves it wholly outside
/// (a face may lie on the box's face), nearest to the segment first.
std::string growPolyhedronAgainstBoxes(const std::vector<BoxObstacle>& boxes, const Eigen::Vector3d& bmin,
                                       const Eigen::Vector3d& bmax, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const std::vector<Eigen::Vector3d>& keep, double box_half, double keep_margin,
                                       Polyhedron* out);

}  // namespace am_mapping::detail
