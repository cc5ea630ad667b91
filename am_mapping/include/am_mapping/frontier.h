// The frontier between known-free and never-observed space of a map built from clouds, for
// display (and exploration). ROS-free; Eigen + OctoMap. Units: metres.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"

namespace am_mapping {

/// The frontier cells of `map`: cells of its bounds grid (VoxelGrid::covering of the bounds,
/// aligned with the OcTree voxels) that are observed free and have at least one never-observed
/// (no node) face neighbour (6-neighbourhood) that is also inside the bounds. cells[i] = 1 on
/// the frontier. One depth-first pass over the tree (subtrees outside the bounds skipped) and
/// one over the grid: its cost follows the tree's size, e.g. ~25 ms for a 0.6 M-node map of a
/// 5 x 7 x 3.5 m scene, ~0.3 s for a 3.7 M-node 20 x 20 x 5 m lidar map (0.1 m, a loaded
/// 2-core machine).
VoxelGrid frontierGrid(const OccupancyMap& map);

/// Centres (m) of frontierGrid()'s frontier cells, in index order (x fastest).
std::vector<Eigen::Vector3d> frontierCentres(const OccupancyMap& map);

}  // namespace am_mapping
