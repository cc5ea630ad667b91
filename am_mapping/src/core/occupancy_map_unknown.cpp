// OccupancyMap: unknown space (never observed by the .bt file) as occupied, on request.
#include <octomap/OcTree.h>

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
  for (const auto& key : unknown) tree_->setNodeValue(key, tree_->getClampingThresMaxLog(), true);
  if (!unknown.empty()) {
    tree_->updateInnerOccupancy();
    touch();
  }
  return unknown.size();
}

}  // namespace am_mapping
