// Reading the `map:` section of a scenario file (yaml-cpp). ROS-free.
#pragma once

#include <stdexcept>
#include <string>

#include "am_mapping/map_spec.h"

namespace YAML {
class Node;
}

namespace am_mapping::io {

/// Bad input: the message names the file, the key and the value.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a `map:` node. `where` names the file (for messages); `base_dir` resolves a
/// relative `octomap:` path. Unknown keys are errors. Throws ScenarioError.
MapSpec parseMapSpec(const YAML::Node& node, const std::string& where, const std::string& base_dir);

/// Loads only the `map:` section of a scenario file. Throws ScenarioError.
MapSpec loadMapSpecFromScenario(const std::string& scenario_file);

}  // namespace am_mapping::io
