// The robot/ parameter section (config/robot.yaml), read the same way by every nodelet
// that needs the robot (planning, bridge, simulator). ROS side only.
#pragma once

#include "am_mapping/ros/param_loader.h"
#include "am_planning/robot_model.h"

namespace am_planning::ros_adapter {

/// Fills `robot` from robot/ (all keys required) and rejects it when RobotConfig::validate()
/// fails; problems are collected in `p` (reported by p.finish()).
void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& robot);

}  // namespace am_planning::ros_adapter
