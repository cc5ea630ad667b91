#include "am_mapping/frontier.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

namespace am_mapping {
namespace {

enum : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Per cell of `g`: kUnknown (no node), kFree or kOccupied, from the tree's leaves (a pruned
/// leaf covers several cells).
std::vector<uint8_t> observationStates(const OccupancyMap& map, const VoxelGrid& g) {
  std::vector<uint8_t> state(size_t(g.numCells()), kUnknown);
  if (state.empty()) return state;
  const octomap::OcTree& tree = map.tree();
  const double res = g.resolution;
  const Eigen::Vector3d& bmin = map.boundsMin();
  const Eigen::Vector3d& bmax = map.boundsMax();
  const octomap::point3d lo(float(bmin.x()), float(bmin.y()), float(bmin.z()));
  const octomap::point3d hi(float(bmax.x()), float(bmax.y()), float(bmax.z()));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const uint8_t v = tree.isNodeOccupied(*it) ? kOccupied : kFree;
    const double s = it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    Eigen::Vector3i a, b;
    for (int k = 0; k < 3; ++k) {  // global indices of the voxels this leaf covers, clipped to the grid
      a(k) = std::max(int(std::lround((c(k) - 0.5 * s) / res)) - g.offset(k), 0);
      b(k) = std::min(int(std::lround((c(k) + 0.5 * s) / res)) - g.offset(k), g.size(k)) - 1;
    }
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) state[size_t(g.index({x, y, z}))] = v;
  }
  return state;
}

}  // namespace

VoxelGrid frontierGrid(const OccupancyMap& map) {
  VoxelGrid g = VoxelGrid::covering(map.boundsMin(), map.boundsMax(), map.resolution());
  const std::vector<uint8_t> state = observationStates(map, g);
  const int nx = g.size.x(), ny = g.size.y(), nz = g.size.z();
  const int64_t sy = nx, sz = int64_t(nx) * ny;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const int64_t i = z * sz + y * sy + x;
        if (state[size_t(i)] != kFree) continue;
        const bool frontier = (x > 0 && state[size_t(i - 1)] == kUnknown) ||
                              (x + 1 < nx && state[size_t(i + 1)] == kUnknown) ||
                              (y > 0 && state[size_t(i - sy)] == kUnknown) ||
                              (y + 1 < ny && state[size_t(i + sy)] == kUnknown) ||
                              (z > 0 && state[size_t(i - sz)] == kUnknown) ||
                              (z + 1 < nz && state[size_t(i + sz)] == kUnknown);
        if (frontier) g.cells[size_t(i)] = 1;
      }
  return g;
}

std::vector<Eigen::Vector3d> frontierCentres(const OccupancyMap& map) {
  const VoxelGrid g = frontierGrid(map);
  std::vector<Eigen::Vector3d> out;
  for (int64_t i = 0; i < g.numCells(); ++i)
    if (g.cells[size_t(i)]) out.push_back(g.centre(g.cellOf(i)));
  return out;
}

}  // namespace am_mapping
