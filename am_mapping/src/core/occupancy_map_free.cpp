// OccupancyMap: known-free space marked by hand (the bubble around the start pose).
#include <octomap/OcTree.h>

#include <cmath>

#include "am_mapping/occupancy_map.h"

namespace am_mapping {
namespace {

constexpr int kKeyCentre = 32768;  // octomap::OcTreeKey of global cell index 0 (voxel_grid.h)

}  // namespace

std::size_t OccupancyMap::markFreeSphere(const Eigen::Vector3d& centre, double radius,
                                         const std::function<bool(const Eigen::Vector3d&)>& keep) {
  if (!(radius > 0.0) || !std::isfinite(radius) || !centre.allFinite()) return 0;
  const double res = resolution();
  const double r2 = radius * radius;
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo(a) = std::max(int(std::floor((centre(a) - radius) / res)), -kKeyCentre);
    hi(a) = std::min(int(std::floor((centre(a) + radius) / res)), kKeyCentre - 1);
  }
  std::size_t marked = 0;
  ownTree();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d c = ((Eigen::Vector3d(x, y, z).array() + 0.5) * res).matrix();
        if ((c - centre).squaredNorm() > r2 || (keep && keep(c))) continue;
        const octomap::OcTreeKey key(uint16_t(x + kKeyCentre), uint16_t(y + kKeyCentre), uint16_t(z + kKeyCentre));
        if (tree_->search(key) != nullptr) continue;  // observed already: occupied stays occupied
        tree_->updateNode(key, false, false);          // one miss, as a ray through it would
        ++marked;
      }
  if (marked > 0) touch();
  return marked;
}

}  // namespace am_mapping
