// Shared by the am_mapping rostest clients.
#pragma once

#include <ros/ros.h>

#include <functional>

namespace am_mapping_test {

/// Polls `cond` until it holds or `timeout_s` (wall clock) passes; callbacks run on the
/// client's async spinner. Returns cond() at the end.
inline bool waitFor(const std::function<bool()>& cond, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (cond()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return cond();
}

}  // namespace am_mapping_test
