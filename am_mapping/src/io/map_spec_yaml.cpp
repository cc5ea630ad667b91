#include "am_mapping/io/map_spec_yaml.h"

#include <yaml-cpp/yaml.h>

#include <set>
#include <sstream>

namespace am_mapping::io {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw ScenarioError(where + ": key '" + key + "': " + what);
}

void rejectUnknownKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where,
                       const std::string& prefix) {
  if (!node.IsMap()) fail(where, prefix, "must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) fail(where, prefix + "." + key, "unknown key");
  }
}

Eigen::Vector3d vec3(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node || !node.IsSequence() || node.size() != 3) fail(where, key, "must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v(i) = node[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(where, key, "value '" + node[i].Scalar() + "' is not a number");
    }
  }
  return v;
}

double number(const YAML::Node& node, const std::string& where, const std::string& key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, key, "value '" + node.Scalar() + "' is not a number");
  }
}

}  // namespace

MapSpec parseMapSpec(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  rejectUnknownKeys(node, {"bounds", "resolution", "boxes", "octomap", "unknown"}, where, "map");
  MapSpec spec;
  if (!node["bounds"]) fail(where, "map.bounds", "is required");
  rejectUnknownKeys(node["bounds"], {"min", "max"}, where, "map.bounds");
  spec.bounds_min = vec3(node["bounds"]["min"], where, "map.bounds.min");
  spec.bounds_max = vec3(node["bounds"]["max"], where, "map.bounds.max");
  if (node["resolution"]) spec.resolution = number(node["resolution"], where, "map.resolution");
  if (node["boxes"]) {
    if (!node["boxes"].IsSequence()) fail(where, "map.boxes", "must be a list");
    for (size_t i = 0; i < node["boxes"].size(); ++i) {
      const std::string key = "map.boxes[" + std::to_string(i) + "]";
      const YAML::Node b = node["boxes"][i];
      rejectUnknownKeys(b, {"min", "max", "yaw"}, where, key);
      BoxObstacle box;
      box.min = vec3(b["min"], where, key + ".min");
      box.max = vec3(b["max"], where, key + ".max");
      if (b["yaw"]) box.yaw = number(b["yaw"], where, key + ".yaw");
      spec.boxes.push_back(box);
    }
  }
  if (node["octomap"]) {
    const std::string file = node["octomap"].as<std::string>();
    spec.octomap_file = (!file.empty() && file[0] == '/') ? file : base_dir + "/" + file;
  }
  if (node["unknown"]) {
    const std::string u = node["unknown"].Scalar();
    if (u != "free" && u != "occupied") fail(where, "map.unknown", "value '" + u + "' is not one of free, occupied");
    spec.unknown_occupied = u == "occupied";
  }
  const std::string why = spec.validate();
  if (!why.empty()) throw ScenarioError(where + ": " + why);
  return spec;
}

MapSpec loadMapSpecFromScenario(const std::string& scenario_file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(scenario_file);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(scenario_file + ": cannot read: " + e.what());
  }
  if (!root["map"]) fail(scenario_file, "map", "is required");
  const auto slash = scenario_file.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : scenario_file.substr(0, slash);
  return parseMapSpec(root["map"], scenario_file, base_dir);
}

}  // namespace am_mapping::io
