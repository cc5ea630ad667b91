// The mapping nodelet's checks of one incoming point cloud, before anything of it reaches the
// map: its stamp (not too old, not in the future), its size (decided from width x height
// before a byte is decoded, so a huge cloud costs bounded time), its transform, its layout,
// its points (not all NaN/Inf) and the robot's own body (SelfFilter, body frames from TF at
// the cloud's stamp). ROS side; the map itself is not touched here.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "am_mapping/nodelets/mapping_config.h"
#include "am_mapping/self_filter.h"

namespace am_mapping {

/// A cloud that passed every check: ready for OccupancyMap::insertCloud.
struct PreparedCloud {
  std::vector<Eigen::Vector3d> points;  ///< m, map frame: finite, none on the robot
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};  ///< m, the sensor frame's origin in the map frame
  ros::Time stamp;
  std::size_t invalid{0};       ///< NaN / Inf points skipped
  std::size_t self_removed{0};  ///< points on the robot removed
};

/// Why a cloud was refused: `key` names the kind (for per-reason throttling), `reason` says it.
struct CloudRefusal {
  std::string key;
  std::string reason;
};

class CloudIntake {
 public:
  /// Throws std::invalid_argument when a self-filter body is invalid (MappingConfig validates).
  CloudIntake(const MappingConfig& config, const tf2_ros::Buffer& tf);

  /// True with *out filled, or false with *refusal (nothing of the cloud should be inserted).
  /// `now` is the ROS time the stamp is checked against. May wait up to tf_timeout per lookup.
  bool prepare(const sensor_msgs::PointCloud2& msg, const ros::Time& now, PreparedCloud* out,
               CloudRefusal* refusal) const;

  const SelfFilter& selfFilter() const { return self_filter_; }

 private:
  bool checkHeader(const sensor_msgs::PointCloud2& msg, const ros::Time& now, CloudRefusal* refusal) const;
  bool removeSelf(const ros::Time& stamp, PreparedCloud* out, CloudRefusal* refusal) const;

  const MappingConfig& config_;
  const tf2_ros::Buffer& tf_;
  SelfFilter self_filter_;
};

}  // namespace am_mapping
