// The robot/ parameter section (config/robot.yaml), read the same way by every nodelet
// that needs the robot (planning, bridge, simulator). ROS side only.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/model/robot_model.h"

namespace am_planning::ros_adapter {

/// Fills `robot` from robot/ (all keys required) and rejects it when RobotConfig::validate()
/// fails; problems are collected in `p` (reported by p.finish()).
void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& robot);

/// Fills `names` from the optional parameter joint_names of `nh` and rejects a list that does
/// not name 2 distinct joints (the arm's joints, in order).
void loadJointNames(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, std::vector<std::string>& names);

}  // namespace am_planning::ros_adapter
