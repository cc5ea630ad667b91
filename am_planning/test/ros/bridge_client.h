// Shared by the bridge rostest clients (bridge_rostest.cpp, bridge_guard_rostest.cpp): what
// the client hears from the bridge and the simulator, condition waits, and hand-built
// rest-to-rest trajectories in the documented layout of am_msgs/CoupledTrajectory.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <am_msgs/CoupledTrajectory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "am_planning/ros/mavros_position_target.h"
#include "am_planning/ros/mavros_state.h"

namespace bridge_test {

using am_planning::mavros_wire::PositionTarget;
using am_planning::mavros_wire::State;

struct Stamped3 {
  double t;
  double x, y, z;
  Eigen::Quaterniond q{Eigen::Quaterniond::Identity()};  ///< base_link in map
  Eigen::Vector3d v_body{Eigen::Vector3d::Zero()};        ///< twist.linear (body frame)
};

/// Everything the client hears, under one lock.
struct Recorder {
  std::mutex m;
  std::vector<PositionTarget> setpoints;
  std::vector<Stamped3> odom;
  std::vector<trajectory_msgs::JointTrajectory> arm;
  sensor_msgs::JointState joints;
  std::vector<std::pair<double, Eigen::Vector2d>> joint_history;  ///< stamp, [joint1, joint2]
  std::string status;
  std::vector<std::string> statuses;
  State state;
  bool has_state{false};
  std::string wire_md5, wire_type;

  void onSetpoint(const ros::MessageEvent<PositionTarget const>& ev) {
    std::lock_guard<std::mutex> l(m);
    setpoints.push_back(*ev.getMessage());
    const auto& h = ev.getConnectionHeader();
    if (h.count("md5sum")) wire_md5 = h.at("md5sum");
    if (h.count("type")) wire_type = h.at("type");
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& o) {
    std::lock_guard<std::mutex> l(m);
    const auto& q = o->pose.pose.orientation;
    const auto& v = o->twist.twist.linear;
    odom.push_back({o->header.stamp.toSec(), o->pose.pose.position.x, o->pose.pose.position.y, o->pose.pose.position.z,
                    Eigen::Quaterniond(q.w, q.x, q.y, q.z), Eigen::Vector3d(v.x, v.y, v.z)});
  }
  void onArm(const trajectory_msgs::JointTrajectory::ConstPtr& a) {
    std::lock_guard<std::mutex> l(m);
    arm.push_back(*a);
  }
  void onJoints(const sensor_msgs::JointState::ConstPtr& j) {
    std::lock_guard<std::mutex> l(m);
    joints = *j;
    if (j->position.size() >= 2) joint_history.push_back({j->header.stamp.toSec(), {j->position[0], j->position[1]}});
  }
  void onStatus(const std_msgs::String::ConstPtr& s) {
    std::lock_guard<std::mutex> l(m);
    status = s->data;
    statuses.push_back(s->data);
  }
  void onState(const State::ConstPtr& s) {
    std::lock_guard<std::mutex> l(m);
    state = *s;
    has_state = true;
  }
};

inline bool waitFor(const std::function<bool()>& cond, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (cond()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return cond();
}

inline std::string status(Recorder* rec) {
  std::lock_guard<std::mutex> l(rec->m);
  return rec->status;
}

inline bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// Setpoints with header.stamp in [a, b]; waits until one past b was received.
inline std::vector<PositionTarget> setpointsIn(Recorder* rec, double a, double b) {
  waitFor([&] {
    std::lock_guard<std::mutex> l(rec->m);
    return !rec->setpoints.empty() && rec->setpoints.back().header.stamp.toSec() > b;
  }, b - ros::Time::now().toSec() + 5.0);
  std::lock_guard<std::mutex> l(rec->m);
  std::vector<PositionTarget> out;
  for (const auto& s : rec->setpoints)
    if (s.header.stamp.toSec() >= a && s.header.stamp.toSec() <= b) out.push_back(s);
  return out;
}

/// Subscribes `r` to everything the clients check (setpoint_raw, odometry, arm trajectories,
/// joint states, the bridge's status, the FCU state); keep the returned handles.
inline std::vector<ros::Subscriber> subscribeAll(ros::NodeHandle& nh, Recorder* r) {
  const auto hints = ros::TransportHints().tcpNoDelay();
  return {nh.subscribe("/mavros/setpoint_raw/local", 2000, &Recorder::onSetpoint, r, hints),
          nh.subscribe("/mavros/local_position/odom", 2000, &Recorder::onOdom, r, hints),
          nh.subscribe("/dynamixel_workbench/joint_trajectory", 2000, &Recorder::onArm, r, hints),
          nh.subscribe("/dynamixel_workbench/joint_states", 2000, &Recorder::onJoints, r, hints),
          nh.subscribe("/bridge/status", 100, &Recorder::onStatus, r),
          nh.subscribe("/mavros/state", 10, &Recorder::onState, r)};
}

/// A rest-to-rest move over T (s) starting at `start`: quintic per position axis, cubic for
/// yaw and joints, one segment (degrees 5 / 3 / 3), in frame "map" for joints joint1, joint2.
struct Move {
  double T{4.0};
  Eigen::Vector3d p0{-1.0, 0.0, 0.6}, p1{-1.0, 0.0, 0.6};
  double yaw0{0.0}, yaw1{0.0};
  Eigen::Vector2d q0{0.6, -0.9}, q1{0.6, -0.9};

  /// Reference position at tau (s since the start), clamped to [0, T].
  Eigen::Vector3d position(double tau) const {
    const double r = std::clamp(tau / T, 0.0, 1.0);
    return p0 + (p1 - p0) * (10 * std::pow(r, 3) - 15 * std::pow(r, 4) + 6 * std::pow(r, 5));
  }

  am_msgs::CoupledTrajectory msg(const ros::Time& start, uint32_t id) const {
    am_msgs::CoupledTrajectory m;
    m.header.frame_id = "map";
    m.header.stamp = start;
    m.plan_id = id;
    m.durations = {T};
    m.position_degree = 5;
    m.yaw_degree = 3;
    m.joint_degree = 3;
    m.joint_names = {"joint1", "joint2"};
    for (int d = 0; d < 3; ++d) {
      const double D = p1(d) - p0(d);
      const double c[6] = {p0(d), 0, 0, 10 * D / std::pow(T, 3), -15 * D / std::pow(T, 4), 6 * D / std::pow(T, 5)};
      m.position_coeffs.insert(m.position_coeffs.end(), c, c + 6);
    }
    auto cubic = [this](double a, double b, std::vector<double>* out) {
      const double D = b - a;
      const double c[4] = {a, 0, 3 * D / (T * T), -2 * D / (T * T * T)};
      out->insert(out->end(), c, c + 4);
    };
    cubic(yaw0, yaw1, &m.yaw_coeffs);
    cubic(q0(0), q1(0), &m.joint_coeffs);
    cubic(q0(1), q1(1), &m.joint_coeffs);
    return m;
  }
};

}  // namespace bridge_test
