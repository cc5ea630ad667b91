#include "am_planning/io/robot_config_yaml.h"

#include "yaml_helpers.h"

namespace am_planning::io {

using namespace detail;

RobotConfig parseRobotConfig(const YAML::Node& node, const std::string& where, const std::string& prefix) {
  rejectUnknownKeys(node,
                    {"shoulder_offset", "link1_length", "link2_length", "body_vertices", "joint_min", "joint_max",
                     "multirotor_mass", "arm_mass"},
                    where, prefix);
  RobotConfig r;
  PitchPitchArm arm;
  auto num = [&](const char* key, double* out) {
    if (node[key]) *out = number(node[key], where, join(prefix, key));
  };
  num("shoulder_offset", &arm.shoulder_offset);
  num("link1_length", &arm.link1_length);
  num("link2_length", &arm.link2_length);
  num("multirotor_mass", &r.multirotor_mass);
  num("arm_mass", &r.arm_mass);
  if (node["joint_min"]) arm.joint_min = vec(node["joint_min"], 2, where, join(prefix, "joint_min"));
  if (node["joint_max"]) arm.joint_max = vec(node["joint_max"], 2, where, join(prefix, "joint_max"));
  const std::string arm_why = arm.validate();
  if (!arm_why.empty()) throw ConfigError(where + ": " + (prefix.empty() ? "" : prefix + ": ") + arm_why);
  r.arm = pitchPitchChain(arm);
  if (node["body_vertices"]) {
    const YAML::Node bv = node["body_vertices"];
    const std::string key = join(prefix, "body_vertices");
    if (!bv.IsSequence() || bv.size() == 0) fail(where, key, "must be a non-empty list of [x, y, z] (got " + show(bv) + ")");
    r.body_vertices.clear();
    for (size_t i = 0; i < bv.size(); ++i)
      r.body_vertices.push_back(vec(bv[i], 3, where, key + "[" + std::to_string(i) + "]"));
  }
  const std::string why = r.validate();
  if (!why.empty()) throw ConfigError(where + ": " + (prefix.empty() ? "" : prefix + ": ") + why);
  return r;
}

RobotConfig loadRobotConfig(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": cannot read: " + e.what());
  }
  return parseRobotConfig(root, file, "");
}

}  // namespace am_planning::io
