// 3-D jump point search on a 26-connected voxel grid. ROS-free.
// Moves go between cell centres: 1, sqrt(2) or sqrt(3) cells long; out-of-grid is blocked.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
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

/// A VoxelGrid prepared for jpsSearch: a copy with a blocked border two cells wide, so that
/// the jumps step by linear offsets without bounds checks. Build it once per grid and share
/// it (immutable, thread-safe) when searching the same grid many times. Grids of at least
/// the given size (none by default) also get, per free cell and each of the six axis directions,
/// how far a straight jump goes (to its jump point or to the blocked cell that ends it):
/// a straight jump, the innermost loop of every diagonal one, is then one lookup (12 bytes a
/// cell; the search's result is the same either way).
class JpsGrid {
 public:
  static constexpr int64_t kStraightTableMinCells = int64_t(1) << 18;
  /// `straight_table_min_cells`: the size from which the tables are built (default: never;
  /// CorridorConfig::jps_jump_tables asks for kStraightTableMinCells).
  explicit JpsGrid(const VoxelGrid& grid, int64_t straight_table_min_cells = std::numeric_limits<int64_t>::max());
  /// Signed steps of the straight jump from padded cell i along axis direction `axis_dir`
  /// (0..5: +x, -x, +y, -y, +z, -z): k > 0, the jump point k steps on; k < 0, the cell -k
  /// steps on is blocked (no jump point before it). nullptr when the grid has no tables.
  const int16_t* straightJumps(int axis_dir) const {
    return straight_[axis_dir].empty() ? nullptr : straight_[axis_dir].data();
  }
  const Eigen::Vector3i& size() const { return size_; }  ///< of the source grid (cells)
  /// Padded linear index of local cell c (c inside the source grid).
  int64_t index(const Eigen::Vector3i& c) const {
    return (int64_t(c.z()) + kPad) * sz_ + (int64_t(c.y()) + kPad) * sy_ + c.x() + kPad;
  }
  Eigen::Vector3i cellOf(int64_t i) const {
    return Eigen::Vector3i(int(i % sy_) - kPad, int((i / sy_) % (sz_ / sy_)) - kPad, int(i / sz_) - kPad);
  }
  bool blocked(const Eigen::Vector3i& c) const {
    return !((c.array() >= 0).all() && (c.array() < size_.array()).all()) || cells_[size_t(index(c))] != 0;
  }
  const uint8_t* cells() const { return cells_.data(); }
  int64_t strideY() const { return sy_; }
  int64_t strideZ() const { return sz_; }
  static constexpr int kPad = 2;

 private:
  void buildStraightJumps();

  Eigen::Vector3i size_;
  int64_t sy_{0}, sz_{0};
  std::vector<uint8_t> cells_;
  std::vector<int16_t> straight_[6];
};

/// Optimal (shortest 26-connected) path from start to goal through free cells of `grid`.
/// found == false when start or goal is blocked or no path exists, or (timed_out) when
/// time_limit_s > 0 passed first. Deterministic: equal-cost ties go to the smaller cell index.
GridSearchResult jpsSearch(const JpsGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s = 0.0);
/// The same on a plain grid (prepares a JpsGrid first: a copy of the grid per call).
GridSearchResult jpsSearch(const VoxelGrid& grid, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                           double time_limit_s = 0.0);

/// A grid `factor` times coarser per axis for jpsSearchGuided(): coarse cell b covers fine
/// cells factor * b .. factor * b + factor - 1 and is free when any of them is free
/// (optimistic: every fine path maps onto a coarse one, so the coarse search cannot miss).
VoxelGrid coarsenFree(const VoxelGrid& fine, int factor);

/// Near-shortest path for large grids: jpsSearch on `fine` with a heuristic that knows the
/// detours, factor * (the 26-connected distance of the cell's block to the goal's block in
/// `coarse` = coarsenFree(fine, factor), by Dijkstra) less one block, or the octile distance
/// when larger. That estimate may exceed the true remaining cost by a little, so the path is
/// near-shortest (geb079 routes: within 0.3 % of the shortest, about half the jump points);
/// found / cells / cost / timed_out as for jpsSearch. Deterministic.
GridSearchResult jpsSearchGuided(const JpsGrid& fine, const JpsGrid& coarse, int factor, const Eigen::Vector3i& start,
                                 const Eigen::Vector3i& goal, double time_limit_s = 0.0);

/// Neighbour-pruning tables (exposed for tests): the natural successor directions of a
/// move, as offsets. For an unobstructed grid these are the non-zero sub-vectors of it.
std::vector<Eigen::Vector3i> jpsNaturalDirections(const Eigen::Vector3i& move);

}  // namespace am_mapping
