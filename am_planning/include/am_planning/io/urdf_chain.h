// The arm chain from a URDF (issue 22), through urdfdom (ROS-free): the serial chain from a
// named base link (the multirotor body) to a named end-effector link. Revolute joints keep
// their axes, origins and limits; fixed joints are folded into the next joint's origin; links
// off the chain (rotors, a sensor mount) are ignored. Refused, with a message that names the
// joint or link: a missing link, a tip that does not hang below the base, a prismatic,
// floating, planar or continuous joint on the chain, a revolute joint without limits.
#pragma once

#include <string>

#include "am_planning/model/arm_chain.h"
#include "am_planning/model/robot_model.h"

namespace am_planning::io {

struct UrdfChainResult {
  ArmChain chain;
  std::string error;  ///< empty on success, else why the URDF was refused
  bool ok() const { return error.empty(); }
};

/// From URDF text (e.g. the robot_description parameter).
UrdfChainResult armChainFromUrdf(const std::string& urdf_xml, const std::string& base_link, const std::string& tip_link);

/// From a URDF file (the tools' --urdf).
UrdfChainResult armChainFromUrdfFile(const std::string& path, const std::string& base_link, const std::string& tip_link);

/// The planner's 2-joint pitch-pitch arm from a chain (until the NLP takes N joints, issue 22):
/// joint 1 straight below the base link at the shoulder offset, both joints about +y (positive
/// towards body -z), joint 2 and the end effector along the previous link's +x, no rotation in
/// the fixed frames. Sets robot's arm geometry and joint limits (the body hull and masses stay),
/// and *joint_rate_max to min(its value, the URDF velocity) per joint; empty on success, else
/// what in the chain differs from that arm.
std::string pitchPitchArmFromChain(const ArmChain& chain, RobotConfig* robot, Eigen::Vector2d* joint_rate_max);

}  // namespace am_planning::io
