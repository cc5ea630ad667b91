// Reading config/robot.yaml (yaml-cpp). ROS-free. Unknown keys are errors.
#pragma once

#include <string>

#include "am_mapping/io/map_spec_yaml.h"  // ScenarioError
#include "am_planning/model/robot_model.h"

namespace YAML {
class Node;
}

namespace am_planning::io {

/// Bad input; the message names the file, the key and the value.
using ConfigError = am_mapping::io::ScenarioError;

/// Parses a robot node: the arm from `urdf` (a URDF file, relative to `base_dir`; the chain from
/// `base_link`, default base_link, to `tip_link`, default end_effector: io/urdf_chain.h), or from
/// the pitch-pitch keys shoulder_offset, link1_length, link2_length, joint_min, joint_max (an
/// older robot file; not together with `urdf`); body_vertices, multirotor_mass, arm_mass. Every
/// key optional, defaults = RobotConfig{}. `where` names the file and `prefix` the key path, for
/// messages. Throws ConfigError (a refused URDF names its joint or link).
RobotConfig parseRobotConfig(const YAML::Node& node, const std::string& where, const std::string& prefix = "",
                             const std::string& base_dir = ".");

/// Loads a robot.yaml file. Throws ConfigError.
RobotConfig loadRobotConfig(const std::string& file);

}  // namespace am_planning::io
