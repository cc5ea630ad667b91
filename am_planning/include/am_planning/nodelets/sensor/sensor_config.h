// Parameters of the simulated onboard sensor nodelet, read in one place with the fail-fast
// ParamLoader (documented, with units, in config/sensor.yaml). ROS side only.
#pragma once

#include <ros/node_handle.h>

#include <Eigen/Geometry>
#include <string>

#include "am_planning/sim/depth_sensor.h"

namespace am_planning::ros_adapter {

struct SensorNodeConfig {
  std::string model_name{"camera"};     ///< camera | lidar: which section of sensor.yaml is used
  std::string frame_id{"map"};          ///< world frame of the odometry
  std::string sensor_frame{"camera_link"};  ///< frame of the published clouds (<model>/frame)
  std::string odom_topic{"/mavros/local_position/odom"};
  /// The true world only the sensor sees: a scenario file's `map:` (boxes, a .bt) and/or a .bt.
  std::string world_scenario;
  std::string world_file;
  /// s; odometry older than this (ROS time, against the frame's time) is not scanned from.
  double odom_timeout_s{0.5};
  uint32_t noise_seed{1};
  Eigen::Isometry3d T_B_S{Eigen::Isometry3d::Identity()};  ///< mount: sensor pose in base_link (<model>/mount)
  DepthSensorConfig sensor;  ///< the <model>/ section (angles in degrees there)
};

/// Throws std::invalid_argument (after a FATAL log naming every bad parameter) on a missing,
/// mistyped or invalid parameter, or when neither world_scenario nor world_file is set.
SensorNodeConfig loadSensorConfig(const ros::NodeHandle& pnh, const std::string& owner);

}  // namespace am_planning::ros_adapter
