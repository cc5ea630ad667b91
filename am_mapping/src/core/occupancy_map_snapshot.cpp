// OccupancyMap as bytes and back: the map snapshots that audits rebuild the map of one
// revision from (OctoMap binary: free, occupied and never-observed space survive).
#include <octomap/OcTree.h>

#include <sstream>
#include <stdexcept>

#include "am_mapping/bt_check.h"
#include "am_mapping/occupancy_map.h"

namespace am_mapping {

std::vector<uint8_t> OccupancyMap::octreeBytes() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeBinaryConst(out);
  const std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

std::unique_ptr<OccupancyMap> OccupancyMap::fromOctreeBytes(const std::vector<uint8_t>& bytes,
                                                            const Eigen::Vector3d& bounds_min,
                                                            const Eigen::Vector3d& bounds_max) {
  const std::string data(bytes.begin(), bytes.end());
  {
    std::istringstream check(data, std::ios::binary);
    const std::string bad = checkBtStream(check, "map snapshot");  // octomap's reader trusts the bits
    if (!bad.empty()) throw std::invalid_argument(bad);
  }
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  std::istringstream in(data, std::ios::binary);
  if (!tree->readBinary(in)) throw std::invalid_argument("map snapshot: OctoMap cannot read the octree bytes");
  auto map = std::make_unique<OccupancyMap>(bounds_min, bounds_max, tree->getResolution());  // checks the bounds
  map->tree_ = std::move(tree);
  map->voxels_beyond_boxes_ = true;
  map->touch();
  return map;
}

}  // namespace am_mapping
