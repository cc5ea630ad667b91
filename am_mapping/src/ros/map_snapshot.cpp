#include "am_mapping/ros/map_snapshot.h"

#include <cmath>
#include <stdexcept>

#include "am_mapping/ros/conversions.h"

namespace am_mapping::ros_util {

am_msgs::MapSnapshot mapSnapshotToMsg(const OccupancyMap& map, const std::string& frame_id, const ros::Time& stamp) {
  am_msgs::MapSnapshot msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.revision = map.revision();
  msg.resolution = map.resolution();
  msg.bounds_min = pointToMsg(map.boundsMin());
  msg.bounds_max = pointToMsg(map.boundsMax());
  msg.octree = map.octreeBytes();
  return msg;
}

std::unique_ptr<OccupancyMap> mapFromSnapshot(const am_msgs::MapSnapshot& msg) {
  auto map = OccupancyMap::fromOctreeBytes(msg.octree, pointFromMsg(msg.bounds_min), pointFromMsg(msg.bounds_max));
  if (!(std::abs(map->resolution() - msg.resolution) <= 1e-9 * std::max(1.0, msg.resolution)))
    throw std::invalid_argument("map snapshot: the octree's resolution " + std::to_string(map->resolution()) +
                                " m is not the message's " + std::to_string(msg.resolution) + " m");
  return map;
}

visualization_msgs::MarkerArray frontierToMarkers(const std::vector<Eigen::Vector3d>& centres, double size,
                                                  const std_msgs::ColorRGBA& color, const std::string& frame_id,
                                                  const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = "frontier";
  m.id = 0;
  m.type = visualization_msgs::Marker::CUBE_LIST;
  m.action = centres.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = size;
  m.color = color;
  m.points.reserve(centres.size());
  for (const auto& c : centres) m.points.push_back(pointToMsg(c));
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(m);
  return arr;
}

}  // namespace am_mapping::ros_util
