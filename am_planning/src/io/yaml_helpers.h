// Small yaml-cpp helpers shared by the readers: every failure names file, key and value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>

#include "am_planning/io/robot_config_yaml.h"

namespace am_planning::io::detail {

[[noreturn]] inline void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw ConfigError(where + ": key '" + key + "': " + what);
}

inline std::string show(const YAML::Node& n) {
  if (!n) return "<missing>";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return "'" + std::string(e.c_str()) + "'";
}

inline void rejectUnknownKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where,
                              const std::string& prefix) {
  if (!node.IsMap()) fail(where, prefix, "must be a mapping (got " + show(node) + ")");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) fail(where, prefix.empty() ? key : prefix + "." + key, "unknown key");
  }
}

inline double number(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node || !node.IsScalar()) fail(where, key, "must be a number (got " + show(node) + ")");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, key, "value " + show(node) + " is not a number");
  }
}

inline int integer(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node || !node.IsScalar()) fail(where, key, "must be an integer (got " + show(node) + ")");
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    fail(where, key, "value " + show(node) + " is not an integer");
  }
}

inline Eigen::VectorXd vec(const YAML::Node& node, int n, const std::string& where, const std::string& key) {
  if (!node || !node.IsSequence() || static_cast<int>(node.size()) != n)
    fail(where, key, "must be a list of " + std::to_string(n) + " numbers (got " + show(node) + ")");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = number(node[i], where, key + "[" + std::to_string(i) + "]");
  return v;
}

inline std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

}  // namespace am_planning::io::detail
