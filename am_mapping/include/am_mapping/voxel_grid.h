// Dense voxel grids derived from the OcTree: occupancy, symmetric inflation, obstacle
// surfaces. ROS-free; Eigen only. A cell with global integer index k (per axis) spans
// [k * res, (k + 1) * res) and so coincides with the OcTree voxel of key k + 32768.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace am_mapping {

struct VoxelGrid {
  double resolution{0.1};                             ///< m, cell edge
  Eigen::Vector3i offset{Eigen::Vector3i::Zero()};    ///< global index of local cell (0,0,0)
  Eigen::Vector3i size{Eigen::Vector3i::Zero()};      ///< cells per axis
  std::vector<uint8_t> cells;                         ///< 1 = blocked, row-major x fastest

  /// An all-free grid of the cells whose centres lie inside [lo, hi] (m).
  static VoxelGrid covering(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution);

  int64_t numCells() const { return int64_t(size.x()) * size.y() * size.z(); }
  bool inside(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < size.array()).all();
  }
  int64_t index(const Eigen::Vector3i& c) const {
    return (int64_t(c.z()) * size.y() + c.y()) * size.x() + c.x();
  }
  Eigen::Vector3i cellOf(int64_t idx) const {
    const int x = int(idx % size.x());
    const int64_t r = idx / size.x();
    return Eigen::Vector3i(x, int(r % size.y()), int(r / size.y()));
  }
  /// Local cell holding p (may be outside the grid).
  Eigen::Vector3i cellAt(const Eigen::Vector3d& p) const;
  /// Centre (m) of a local cell.
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const {
    return ((c + offset).cast<double>().array() + 0.5).matrix() * resolution;
  }
  /// Out-of-grid cells count as blocked: the search never leaves the map bounds.
  bool blocked(const Eigen::Vector3i& c) const { return !inside(c) || cells[size_t(index(c))] != 0; }
  bool blockedAt(const Eigen::Vector3d& p) const { return blocked(cellAt(p)); }
  int64_t countBlocked() const;
};

/// Squared Euclidean distance, in cells^2, from every cell centre to the nearest blocked
/// cell centre (exact separable transform; a very large value when the grid has none).
std::vector<float> squaredDistanceCells(const VoxelGrid& grid);

/// Blocks every cell whose centre is within `radius` (m) of a blocked cell's centre.
/// Symmetric and exact (ball of the given radius around every blocked cell).
VoxelGrid inflate(const VoxelGrid& grid, double radius);

/// Blocked cells with at least one free in-grid cell among their 26 neighbours: a convex
/// set that contains a free point and no surface cell contains no blocked cell at all.
VoxelGrid surfaceCells(const VoxelGrid& grid);

/// 26-connected components of the free cells: labels[i] = component id (0, 1, ...) or -1
/// for blocked cells. Returns the size (cells) of each component. Ids are numbered in the
/// order of each component's first cell (linear index).
std::vector<int64_t> labelFreeComponents(const VoxelGrid& grid, std::vector<int>* labels);

/// The same 26-connected components as labelFreeComponents(), held compactly as runs of free
/// cells along x (union-find over the runs of neighbouring rows): a few milliseconds and a
/// few hundred kB for a building map, so a path search can tell "unreachable" at once.
/// Immutable after construction (safe to share between threads).
class FreeComponents {
 public:
  explicit FreeComponents(const VoxelGrid& grid);
  /// Component id of local cell c (the ids of labelFreeComponents()), -1 when c is blocked
  /// or outside the grid. O(log runs in its row).
  int label(const Eigen::Vector3i& c) const;
  /// Cells per component, by id.
  const std::vector<int64_t>& sizes() const { return sizes_; }

 private:
  struct Run {
    int x0, x1;  ///< free cells x0 .. x1 (inclusive)
    int id;
  };
  Eigen::Vector3i size_;
  std::vector<Run> runs_;            ///< rows in linear order, runs by x
  std::vector<int64_t> row_begin_;   ///< first run of row (y, z) at row_begin_[z * ny + y]
  std::vector<int64_t> sizes_;
  friend std::vector<int64_t> labelFreeComponents(const VoxelGrid&, std::vector<int>*);
};

}  // namespace am_mapping
