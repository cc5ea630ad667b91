// Throttled warnings that still report every distinct problem: a reason is let through at
// once when it differs from the last one, the same reason again only after a period. For the
// nodelets' bad-input warnings (ROS side only; wall clock, so a /clock jump cannot mute them).
#pragma once

#include <ros/time.h>

#include <mutex>
#include <string>

namespace am_mapping::ros_util {

class ReasonThrottle {
 public:
  explicit ReasonThrottle(double period_s = 5.0) : period_(period_s) {}

  /// True when `reason` should be logged now. Thread-safe.
  bool pass(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    if (reason == last_ && now - last_time_ < period_) return false;
    last_ = reason;
    last_time_ = now;
    return true;
  }

 private:
  std::mutex mutex_;
  ros::WallDuration period_;
  std::string last_;
  ros::WallTime last_time_;
};

}  // namespace am_mapping::ros_util
