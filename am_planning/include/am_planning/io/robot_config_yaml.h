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

/// Parses a robot node (keys: shoulder_offset, link1_length, link2_length, body_vertices,
/// joint_min, joint_max, multirotor_mass, arm_mass; all optional, defaults = RobotConfig{}).
/// `where` names the file and `prefix` the key path, for messages. Throws ConfigError.
RobotConfig parseRobotConfig(const YAML::Node& node, const std::string& where, const std::string& prefix = "");

/// Loads a robot.yaml file. Throws ConfigError.
RobotConfig loadRobotConfig(const std::string& file);

}  // namespace am_planning::io
