// The arm chain from a URDF (issue 22), through urdfdom (ROS-free): the serial chain from a
// named base link (the multirotor body) to a named end-effector link. Revolute joints keep
// their axes, origins and limits; fixed joints are folded into the next joint's origin; links
// off the chain (rotors, a sensor mount) are ignored. Refused, with a message that names the
// joint or link: a missing link, a tip that does not hang below the base, a prismatic,
// floating, planar or continuous joint on the chain, a revolute joint without limits.
#pragma once

#include <string>

#include "am_planning/model/arm_chain.h"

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

}  // namespace am_planning::io
