#include "am_mapping/map_spec.h"

#include <cmath>
#include <sstream>

namespace am_mapping {

bool BoxObstacle::contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  // Rotate p into the box frame (inverse yaw about the vertical centre axis).
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - centre;
  const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  return (local.cwiseAbs().array() <= (half.array() + margin)).all();
}

std::string MapSpec::validate() const {
  std::ostringstream why;
  if ((bounds_min.array() >= bounds_max.array()).any()) why << "map.bounds: min must be < max per axis; ";
  if (!(resolution > 0.0)) why << "map.resolution must be > 0 (got " << resolution << "); ";
  for (size_t i = 0; i < boxes.size(); ++i)
    if ((boxes[i].min.array() >= boxes[i].max.array()).any())
      why << "map.boxes[" << i << "]: min must be < max per axis; ";
  return why.str();
}

}  // namespace am_mapping
