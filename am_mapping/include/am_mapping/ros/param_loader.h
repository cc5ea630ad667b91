// Fail-fast ROS parameter loading shared by every am_planner nodelet (ROS side only,
// never included by a core library). Collects every problem, then stops loudly.
#pragma once

#include <ros/ros.h>

#include <Eigen/Core>
#include <cmath>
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

  /// A fixed-size list of N numbers; keeps `out` when absent and not required.
  template <int N>
  void fixedVector(const std::string& name, Eigen::Matrix<double, N, 1>& out, bool is_required) {
    std::vector<double> v;
    if (!nh_.hasParam(name)) {
      if (is_required) fail(name, "is required but not set (a list of " + std::to_string(N) + " numbers)");
      return;
    }
    if (!nh_.getParam(name, v) || static_cast<int>(v.size()) != N) {
      fail(name, "must be a list of " + std::to_string(N) + " numbers");
      return;
    }
    for (int i = 0; i < N; ++i) out(i) = v[i];
  }

  /// A 3-vector given as a list of 3 numbers.
  void vector3(const std::string& name, Eigen::Vector3d& out, bool is_required) {
    fixedVector<3>(name, out, is_required);
  }

  /// A required, non-empty list of [x, y, z] points (numbers, integers allowed).
  void pointList(const std::string& name, std::vector<Eigen::Vector3d>& out) {
    XmlRpc::XmlRpcValue list;
    if (!nh_.getParam(name, list)) {
      fail(name, "is required but not set (a list of [x, y, z] points)");
      return;
    }
    bool ok = list.getType() == XmlRpc::XmlRpcValue::TypeArray && list.size() > 0;
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; ok && i < list.size(); ++i) {
      XmlRpc::XmlRpcValue& item = list[i];
      if (item.getType() != XmlRpc::XmlRpcValue::TypeArray || item.size() != 3) {
        ok = false;
        break;
      }
      Eigen::Vector3d q;
      for (int k = 0; k < 3; ++k) q(k) = number(item[k], &ok);
      points.push_back(q);
    }
    if (!ok) {
      fail(name, "must be a non-empty list of [x, y, z] points");
      return;
    }
    out = points;
  }

  /// Rejects a value that is not finite and > 0 (>= 0 with allow_zero).
  void positive(const std::string& name, double value, bool allow_zero = false) {
    if (!(allow_zero ? value >= 0.0 : value > 0.0) || !std::isfinite(value)) {
      std::ostringstream why;
      why << (allow_zero ? "must be >= 0" : "must be > 0") << " (got " << value << ")";
      fail(name, why.str());
    }
  }

  /// The fully resolved name of a parameter (for messages passed to reject()).
  std::string resolve(const std::string& name) const { return nh_.resolveName(name); }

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
  static double number(XmlRpc::XmlRpcValue& v, bool* ok) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    *ok = false;
    return 0.0;
  }

  void fail(const std::string& name, const std::string& what) {
    errors_.push_back(nh_.resolveName(name) + " " + what);
  }

  ros::NodeHandle nh_;
  std::string owner_;
  std::vector<std::string> errors_;
};

}  // namespace am_mapping::ros_util
