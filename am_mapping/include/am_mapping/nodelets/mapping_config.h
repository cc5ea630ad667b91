// Parameters of the mapping nodelet (am_mapping/MappingNodelet), read in one place with the
// fail-fast ParamLoader and validated; documented, with units, in config/mapping.yaml. ROS side.
#pragma once

#include <ros/node_handle.h>
#include <std_msgs/ColorRGBA.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/self_filter.h"

namespace am_mapping {

/// Everything the nodelet reads from its private parameters (units: m, s).
struct MappingConfig {
  std::string frame_id{"map"};                     ///< map frame of every output
  Eigen::Vector3d bounds_min{-2.5, -3.5, -0.5};    ///< m, bounds of a map without file/scenario
  Eigen::Vector3d bounds_max{2.5, 3.5, 3.0};       ///< m
  double resolution{0.1};                          ///< m, voxel edge of a map without file/scenario
  std::string map_file;                            ///< .bt loaded at start; its bounding box is the bounds
  std::string scenario;                            ///< scenario .yaml whose `map:` gives bounds, resolution, boxes
  std::string unknown_space{"free"};               ///< free | occupied: space map_file never observed
  std::string shared_map_name{"am_map"};           ///< SharedMap::registry name the planner reads
  double insert_period_s{0.2};                     ///< s, period of the cloud insertion timer
  double markers_period_s{1.0};                    ///< s, least time between ~occupied_cells / ~frontier updates
  double tf_timeout_s{0.2};                        ///< s, wait for the cloud's transform
  CloudInsertConfig cloud;                         ///< max_range (m), downsample_voxel (m, 0 = resolution)
  int max_cloud_points{1000000};                   ///< larger clouds are refused before they are read
  double max_cloud_age_s{1.0};                     ///< s, clouds stamped longer ago than this are refused
  double max_cloud_future_s{0.2};                  ///< s, clouds stamped further ahead than this are refused
  std::vector<SelfBody> self_bodies;               ///< self_filter/bodies; empty: no self-filter
  std::string odom_topic{"/mavros/local_position/odom"};  ///< odometry for the free bubble
  double free_bubble_radius{0.0};                  ///< m, known-free sphere at the first odometry; 0 = off
  bool expect_clouds{false};                       ///< publish ~sensor_status (a cloud_in is expected)
  double sensor_timeout_s{1.0};                    ///< s, no insertion for this long -> TIMEOUT / DROPPING
  bool publish_snapshots{false};                   ///< ~map_snapshot after every change of the map
  std_msgs::ColorRGBA frontier_color;              ///< ~frontier cubes (r, g, b, a in 0..1)
  CorridorConfig corridor;                         ///< inflation etc., see corridor_builder.h
  std::string search_method{"jps"};                ///< jps | rrt_connect | informed_rrt_star

  /// Throws std::invalid_argument (after a FATAL log naming every bad parameter) on a missing,
  /// mistyped or invalid parameter, a bad self-filter body among them.
  static MappingConfig load(const ros::NodeHandle& pnh, const std::string& owner);
  /// Empty when valid, else every problem (parameter names resolved in `pnh`).
  std::string validate(const ros::NodeHandle& pnh) const;
};

}  // namespace am_mapping
