// The robot/ parameter section (config/robot.yaml: the body hull and masses) and the arm from the
// URDF on the parameter server, read the same way by every nodelet that needs the robot
// (planning, bridge, simulator), and the per-joint parameters sized by that arm. ROS side only.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "am_mapping/ros/param_loader.h"
#include "am_planning/model/robot_model.h"

namespace am_planning::ros_adapter {

/// Fills `robot`: robot/body_vertices, robot/multirotor_mass and robot/arm_mass (required), and
/// the arm from the URDF in robot/description_param (default /robot_description), the chain
/// from robot/base_link (default base_link) to robot/tip_link (default end_effector); rejects a
/// missing or refused URDF (naming the joint or link) and a RobotConfig::validate() failure.
/// Problems are collected in `p` (reported by p.finish()).
void loadRobotConfig(am_mapping::ros_util::ParamLoader& p, RobotConfig& robot);

/// Fills `names` from the optional parameter joint_names of `nh` (the servos' names of the
/// arm's joints, in chain order) and rejects a list that does not name `dof` distinct joints.
void loadJointNames(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, int dof,
                    std::vector<std::string>& names);

/// "a, b, c": joint names for messages.
inline std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// A per-joint list parameter (e.g. limits/joint_rate_max): `dof` numbers; when absent and not
/// required, `out` keeps its default (which the Config's validate() checks against the arm).
void loadJointVector(am_mapping::ros_util::ParamLoader& p, const ros::NodeHandle& nh, const std::string& name, int dof,
                     JointVector& out, bool is_required);

}  // namespace am_planning::ros_adapter
