// Fail-fast ROS parameter loading shared by every am_planner nodelet (ROS side only,
// never included by a core library). Collects every problem, then stops loudly.
#pragma once

#include <ros/ros.h>

#include <Eigen/Core>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace am_mapping::ros_util {

/// Reads parameters of one nodelet. `required` parameters have no silent default:
/// a missing or mistyped one is recorded, and `finish()` throws with all of them.
class ParamLoader {
 public:
  ParamLoader(const ros::NodeHandle& nh, std::string owner) : nh_(nh), owner_(std::move(owner)) {}

  template <typename T>
  void required(const std::string& name, T& out) {
    if (!nh_.hasParam(name)) {
      fail(name, "is required but not set");
    } else if (!nh_.getParam(name, out)) {
      fail(name, "has the wrong type");
    }
  }

  /// Keeps `out` (the documented default of the Config struct) when the parameter is absent.
  template <typename T>
  void optional(const std::string& name, T& out) {
    if (nh_.hasParam(name) && !nh_.getParam(name, out)) fail(name, "has the wrong type");
  }

  /// A 3-vector given as a list of 3 numbers.
  void vector3(const std::string& name, Eigen::Vector3d& out, bool is_required) {
    std::vector<double> v;
    if (!nh_.hasParam(name)) {
      if (is_required) fail(name, "is required but not set (a list of 3 numbers)");
      return;
    }
    if (!nh_.getParam(name, v) || v.size() != 3) {
      fail(name, "must be a list of 3 numbers");
      return;
    }
    out = Eigen::Vector3d(v[0], v[1], v[2]);
  }

  /// Records a validation failure found by the caller (e.g. Config::validate()).
  void reject(const std::string& why) {
    if (!why.empty()) errors_.push_back(why);
  }

  /// Throws std::invalid_argument naming every bad parameter; logs it as FATAL first.
  void finish() const {
    if (errors_.empty()) return;
    std::ostringstream msg;
    msg << owner_ << ": bad parameters, refusing to start:";
    for (const auto& e : errors_) msg << "\n  - " << e;
    ROS_FATAL_STREAM(msg.str());
    throw std::invalid_argument(msg.str());
  }

 private:
  void fail(const std::string& name, const std::string& what) {
    errors_.push_back(nh_.resolveName(name) + " " + what);
  }

  ros::NodeHandle nh_;
  std::string owner_;
  std::vector<std::string> errors_;
};

}  // namespace am_mapping::ros_util
