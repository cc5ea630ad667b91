// 3-D jump point search on a 26-connected voxel grid. ROS-free.
// Moves go between cell centres: 1, sqrt(2) or sqrt(3) cells long; out-of-grid is blocked.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "am_mapping/voxel_grid.h"

namespace am_mapping {

struct GridSearchResult {
  bool found{false};
  std::vector<Eigen::Vector3i> cells;  ///< jump points start .. goal (the pruned path)
  double cost{0.0};                    ///< path length in cells
  std::size_t expansions{0};           ///< jump points popped from the open list
  bool timed_out{false};               ///< gave up at the time limit (found is false)
};

/// Optimal (shortest 26-connected) path from start to goal through free cells of `grid`.
/// found == false when start or goal is blocked or no path exists, or (timed_out) when
/// time_limit_s > 0 passed first.
GridSearchResult jpsSearch(const VoxelGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s = 0.0);

/// Neighbour-pruning tables (exposed for tests): the natural successor directions of a
/// move, as offsets. For an unobstructed grid these are the non-zero sub-vectors of it.
std::vector<Eigen::Vector3i> jpsNaturalDirections(const Eigen::Vector3i& move);

}  // namespace am_mapping
