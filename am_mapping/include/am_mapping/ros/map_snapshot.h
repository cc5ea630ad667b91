// ROS side of the map snapshots (am_msgs/MapSnapshot) and of the frontier display, in
// libam_mapping_ros: the mapping nodelet publishes them, audits (tests, bag readers) rebuild
// the map of one revision with mapFromSnapshot.
#pragma once

#include <am_msgs/MapSnapshot.h>
#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"

namespace am_mapping::ros_util {

/// The map as a snapshot: revision, resolution, bounds and octree bytes, all of `map` as it is
/// now. Call it under the read lock the bytes must match (SharedMap::read()).
am_msgs::MapSnapshot mapSnapshotToMsg(const OccupancyMap& map, const std::string& frame_id, const ros::Time& stamp);

/// The map of a snapshot (OccupancyMap::fromOctreeBytes: free, occupied and never-observed
/// voxels as they were; a new revision of this process, msg.revision names the original).
/// Throws std::invalid_argument with the reason on bad bytes, bounds or resolution.
std::unique_ptr<OccupancyMap> mapFromSnapshot(const am_msgs::MapSnapshot& msg);

/// One CUBE_LIST (ns "frontier", id 0, cube edge `size`, one colour) of the cell centres; DELETE
/// when there are none, so an emptied frontier vanishes.
visualization_msgs::MarkerArray frontierToMarkers(const std::vector<Eigen::Vector3d>& centres, double size,
                                                  const std_msgs::ColorRGBA& color, const std::string& frame_id,
                                                  const ros::Time& stamp);

}  // namespace am_mapping::ros_util
