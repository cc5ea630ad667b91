// A sensor model of config/sensor.yaml from the parameter server, fail-fast (ParamLoader):
// the simulated sensor nodelet reads its own, the planning nodelet the one it plans turns to
// look for (online/sensor/). ROS side only.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/sim/depth_sensor.h"

namespace am_planning::ros_adapter {

/// <ns>/mount: xyz (m) and rpy (rad, roll-pitch-yaw about the fixed axes, as URDF): the
/// sensor's pose in base_link.
Eigen::Isometry3d loadSensorMount(am_mapping::ros_util::ParamLoader& p, const std::string& ns);
/// The <ns>/ model section into `s` (whose kind selects the keys; angles in degrees there):
/// every key required, so that a typo never falls back to a default.
void loadSensorModel(am_mapping::ros_util::ParamLoader& p, const std::string& ns, DepthSensorConfig& s);

}  // namespace am_planning::ros_adapter
