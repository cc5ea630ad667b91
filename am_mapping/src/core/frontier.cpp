#include "am_mapping/frontier.h"

#include <octomap/OcTree.h>


namespace am_mapping {
namespace {

enum : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

constexpr int kKeyCentre = 32768;  // octomap::OcTreeKey of global cell index 0 (voxel_grid.h)
constexpr int kTreeDepth = 16;

/// The grid's key range and the states being filled.
struct Fill {
  const octomap::OcTree& tree;
  const VoxelGrid& g;
  Eigen::Vector3i lo, hi;  ///< keys of the grid's first and last cell per axis
  std::vector<uint8_t>& state;
};

/// Depth-first over the tree: a leaf covering voxels [k, k + size) per axis (its min-corner key)
/// sets their state; subtrees outside the grid are skipped. Much cheaper than the leaf
/// iterators, which compute coordinates for every leaf.
void visit(const Fill& f, const octomap::OcTreeNode* node, int depth, const Eigen::Vector3i& k) {
  const int size = 1 << (kTreeDepth - depth);
  if (((k.array() + size - 1) < f.lo.array()).any() || (k.array() > f.hi.array()).any()) return;
  if (!f.tree.nodeHasChildren(node)) {
    const uint8_t v = f.tree.isNodeOccupied(node) ? kOccupied : kFree;
    const Eigen::Vector3i a = k.cwiseMax(f.lo) - f.lo, b = (k.array() + size - 1).matrix().cwiseMin(f.hi) - f.lo;
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const int64_t row = f.g.index({0, y, z});
        for (int x = a.x(); x <= b.x(); ++x) f.state[size_t(row + x)] = v;
      }
    return;
  }
  const int half = size / 2;
  for (unsigned i = 0; i < 8; ++i)
    if (f.tree.nodeChildExists(node, i))
      visit(f, f.tree.getNodeChild(node, i), depth + 1,
            k + Eigen::Vector3i((i & 1) ? half : 0, (i & 2) ? half : 0, (i & 4) ? half : 0));
}

/// Per cell of `g`: kUnknown (no node), kFree or kOccupied, from the tree's leaves (a pruned
/// leaf covers several cells).
std::vector<uint8_t> observationStates(const OccupancyMap& map, const VoxelGrid& g) {
  std::vector<uint8_t> state(size_t(g.numCells()), kUnknown);
  const octomap::OcTree& tree = map.tree();
  if (state.empty() || tree.getRoot() == nullptr) return state;
  const Eigen::Vector3i lo = g.offset.array() + kKeyCentre;
  const Fill f{tree, g, lo, (lo.array() + g.size.array() - 1).matrix(), state};
  visit(f, tree.getRoot(), 0, Eigen::Vector3i::Zero());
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
