// OccupancyMap: unknown space (never observed) as occupied, on request, and the grid of
// every cell not known to be free.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"

namespace am_mapping {

std::size_t OccupancyMap::markUnknownOccupied(const octomap::OcTree& observed) {
  const VoxelGrid g = VoxelGrid::covering(bounds_min_, bounds_max_, resolution());
  std::vector<octomap::OcTreeKey> unknown;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Eigen::Vector3d c = g.centre(Eigen::Vector3i(x, y, z));
        if (!observed.search(c.x(), c.y(), c.z())) unknown.push_back(tree_->coordToKey(c.x(), c.y(), c.z()));
      }
  // Collected first: `observed` may be this map's own tree.
  if (!unknown.empty()) ownTree();
  for (const auto& key : unknown) tree_->setNodeValue(key, tree_->getClampingThresMaxLog(), true);
  if (!unknown.empty()) {
    tree_->updateInnerOccupancy();
    voxels_beyond_boxes_ = true;
    touch();
  }
  return unknown.size();
}

namespace {
/// Calls visit(cell) for every cell of `g` whose centre lies within `radius` of `centre`,
/// farther than `keep_free` from `keep_centre`, and that `tree` never observed (no node).
template <typename Visit>
void forUnknownCellsNear(const VoxelGrid& g, const octomap::OcTree& tree, const Eigen::Vector3d& centre, double radius,
                         const Eigen::Vector3d& keep_centre, double keep_free, Visit visit) {
  if (g.numCells() == 0 || !(radius > 0.0)) return;
  const Eigen::Vector3i lo = g.cellAt(centre - Eigen::Vector3d::Constant(radius)).cwiseMax(0);
  const Eigen::Vector3i hi = g.cellAt(centre + Eigen::Vector3d::Constant(radius)).cwiseMin(g.size - Eigen::Vector3i::Ones());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i cell(x, y, z);
        const Eigen::Vector3d c = g.centre(cell);
        if ((c - centre).norm() > radius || (c - keep_centre).norm() <= keep_free) continue;
        if (!tree.search(c.x(), c.y(), c.z())) visit(cell);
      }
}
}  // namespace

std::size_t OccupancyMap::markUnknownOccupiedNear(const Eigen::Vector3d& centre, double radius,
                                                  const Eigen::Vector3d& keep_centre, double keep_free) {
  const VoxelGrid g = VoxelGrid::covering(bounds_min_, bounds_max_, resolution());
  std::vector<octomap::OcTreeKey> unknown;
  forUnknownCellsNear(g, *tree_, centre, radius, keep_centre, keep_free, [&](const Eigen::Vector3i& cell) {
    const Eigen::Vector3d c = g.centre(cell);
    unknown.push_back(tree_->coordToKey(c.x(), c.y(), c.z()));
  });
  if (!unknown.empty()) ownTree();
  for (const auto& key : unknown) tree_->setNodeValue(key, tree_->getClampingThresMaxLog(), true);
  if (!unknown.empty()) {
    tree_->updateInnerOccupancy();
    voxels_beyond_boxes_ = true;
    touch();
  }
  return unknown.size();
}

std::unique_ptr<const OccupancyMap> OccupancyMap::withUnknownOccupiedNear(const Eigen::Vector3d& centre, double radius,
                                                                          const Eigen::Vector3d& keep_centre,
                                                                          double keep_free) const {
  auto view = std::make_unique<OccupancyMap>(bounds_min_, bounds_max_, resolution());
  view->tree_ = tree_;  // shared, read through the const view only
  view->boxes_ = boxes_;
  view->voxels_beyond_boxes_ = voxels_beyond_boxes_;
  auto overlay = std::make_shared<VoxelGrid>(VoxelGrid::covering(bounds_min_, bounds_max_, resolution()));
  if (overlay_) overlay->cells = overlay_->cells;
  bool marked = false;
  forUnknownCellsNear(*overlay, *tree_, centre, radius, keep_centre, keep_free, [&](const Eigen::Vector3i& cell) {
    overlay->cells[std::size_t(overlay->index(cell))] = 1;
    marked = true;
  });
  // As markUnknownOccupiedNear: marked voxels make the map voxels throughout; otherwise the
  // view is this map (its revision too, so that caches keyed by revision are shared).
  if (!marked && !overlay_) {
    view->revision_ = revision_;
    return view;
  }
  view->overlay_ = std::move(overlay);
  view->voxels_beyond_boxes_ = true;
  view->touch();
  return view;
}

std::unique_ptr<const OccupancyMap> OccupancyMap::withOccupiedGrown(int cells, const Eigen::Vector3d& keep_centre,
                                                                    double keep_free) const {
  auto view = std::make_unique<OccupancyMap>(bounds_min_, bounds_max_, resolution());
  view->tree_ = tree_;  // shared, read through the const view only
  view->boxes_ = boxes_;
  view->voxels_beyond_boxes_ = true;
  const std::shared_ptr<const VoxelGrid> occupied = occupancyGrid();
  // The ball of radius sqrt(3) k cells holds the cube of k cells (exactly that cube for k = 1).
  auto overlay = std::make_shared<VoxelGrid>(
      inflate(*occupied, std::sqrt(3.0) * std::max(cells, 0) * resolution() * (1.0 + 1e-6)));
  if (keep_free > 0.0) {
    const Eigen::Vector3i lo = overlay->cellAt(keep_centre - Eigen::Vector3d::Constant(keep_free)).cwiseMax(0);
    const Eigen::Vector3i hi =
        overlay->cellAt(keep_centre + Eigen::Vector3d::Constant(keep_free)).cwiseMin(overlay->size - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          const auto i = std::size_t(overlay->index(c));
          if ((overlay->centre(c) - keep_centre).norm() <= keep_free) overlay->cells[i] = occupied->cells[i];
        }
  }
  view->overlay_ = overlay;
  view->touch();
  // The overlay holds every occupied cell (the tree's included): it is the view's occupancy
  // grid, so the planner need not paint the tree a second time.
  view->grid_cache_ = std::move(overlay);
  view->grid_cache_revision_ = view->revision_;
  return view;
}

std::shared_ptr<const VoxelGrid> OccupancyMap::blockedGrid() const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (blocked_cache_ && blocked_cache_revision_ == revision_) return blocked_cache_;
  auto g = std::make_shared<VoxelGrid>(VoxelGrid::covering(bounds_min_, bounds_max_, resolution()));
  std::fill(g->cells.begin(), g->cells.end(), uint8_t(1));  // unknown until a free leaf says otherwise
  paintLeaves(false, 0, g.get());
  blocked_cache_ = g;
  blocked_cache_revision_ = revision_;
  return blocked_cache_;
}

}  // namespace am_mapping
