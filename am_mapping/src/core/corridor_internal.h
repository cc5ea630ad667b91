// CorridorBuilder internals (private to src/core, not installed), shared by its two files:
// corridor_builder.cpp (checks, path search, decomposition along the path, certification) and
// corridor_grow.cpp (one polyhedron around one path segment).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "am_mapping/polyhedron.h"
#include "am_mapping/voxel_grid.h"

namespace am_mapping::detail {

/// "(x, y, z)" with three decimals, for the reasons (corridor_builder.cpp).
std::string fmt(const Eigen::Vector3d& p);

/// One polyhedron around segment a-b that also contains `keep`, clipped to a box of half-size
/// box_half around them and to the map bounds [bmin, bmax]; a-b and `keep` stay keep_margin
/// inside it. Empty reason on success (corridor_grow.cpp).
std::string growPolyhedron(const VoxelGrid& surface, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                           double box_half, double keep_margin, Polyhedron* out);

}  // namespace am_mapping::detail
