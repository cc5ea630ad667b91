#include "am_planning/io/robot_config_yaml.h"

#include <cmath>

#include "am_planning/io/urdf_chain.h"
#include "yaml_helpers.h"

namespace am_planning::io {

using namespace detail;

namespace {

/// The arm: the URDF's chain (`urdf`, `base_link`, `tip_link`), or the pitch-pitch keys of the
/// paper's arm (an older robot file); not both.
ArmChain parseArm(const YAML::Node& node, const std::string& where, const std::string& prefix, const std::string& base_dir) {
  const char* pitch_pitch[] = {"shoulder_offset", "link1_length", "link2_length", "joint_min", "joint_max"};
  bool any_pitch_pitch = false;
  for (const char* k : pitch_pitch) any_pitch_pitch = any_pitch_pitch || static_cast<bool>(node[k]);
  if (node["urdf"]) {
    if (any_pitch_pitch) fail(where, join(prefix, "urdf"), "cannot be given together with the pitch-pitch arm keys");
    const std::string file = node["urdf"].Scalar();
    const std::string path = !file.empty() && file[0] == '/' ? file : base_dir + "/" + file;
    const std::string base = node["base_link"] ? node["base_link"].Scalar() : "base_link";
    const std::string tip = node["tip_link"] ? node["tip_link"].Scalar() : "end_effector";
    UrdfChainResult chain = armChainFromUrdfFile(path, base, tip);
    if (!chain.ok()) fail(where, join(prefix, "urdf"), "'" + path + "': " + chain.error);
    if (node["approach_axis"]) {
      const Eigen::Vector3d a = vec(node["approach_axis"], 3, where, join(prefix, "approach_axis"));
      if (!(std::abs(a.norm() - 1.0) < 1e-6)) fail(where, join(prefix, "approach_axis"), "must be a unit vector");
      chain.chain.approach_axis = a;
    }
    return chain.chain;
  }
  if (node["base_link"] || node["tip_link"] || node["approach_axis"]) fail(where, join(prefix, "base_link"), "needs `urdf`");
  PitchPitchArm arm;
  auto num = [&](const char* key, double* out) {
    if (node[key]) *out = number(node[key], where, join(prefix, key));
  };
  num("shoulder_offset", &arm.shoulder_offset);
  num("link1_length", &arm.link1_length);
  num("link2_length", &arm.link2_length);
  if (node["joint_min"]) arm.joint_min = vec(node["joint_min"], 2, where, join(prefix, "joint_min"));
  if (node["joint_max"]) arm.joint_max = vec(node["joint_max"], 2, where, join(prefix, "joint_max"));
  const std::string arm_why = arm.validate();
  if (!arm_why.empty()) throw ConfigError(where + ": " + (prefix.empty() ? "" : prefix + ": ") + arm_why);
  return pitchPitchChain(arm);
}

}  // namespace

RobotConfig parseRobotConfig(const YAML::Node& node, const std::string& where, const std::string& prefix,
                             const std::string& base_dir) {
  rejectUnknownKeys(node,
                    {"urdf", "base_link", "tip_link", "approach_axis", "shoulder_offset", "link1_length", "link2_length", "body_vertices",
                     "joint_min", "joint_max", "multirotor_mass", "arm_mass"},
                    where, prefix);
  RobotConfig r;
  r.arm = parseArm(node, where, prefix, base_dir);
  if (node["multirotor_mass"]) r.multirotor_mass = number(node["multirotor_mass"], where, join(prefix, "multirotor_mass"));
  if (node["arm_mass"]) r.arm_mass = number(node["arm_mass"], where, join(prefix, "arm_mass"));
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
  const auto slash = file.find_last_of('/');
  return parseRobotConfig(root, file, "", slash == std::string::npos ? "." : file.substr(0, slash));
}

}  // namespace am_planning::io
