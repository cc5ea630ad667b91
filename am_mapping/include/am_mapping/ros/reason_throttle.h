// Throttled warnings that still report every distinct problem: a reason is let through at
// once when it differs from the last one, the same reason again only after a period. For the
// nodelets' bad-input warnings (ROS side only; wall clock, so a /clock jump cannot mute them).
#pragma once

#include <ros/time.h>

#include <cstddef>
#include <map>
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

/// The throttling key of a reason text: every run of digits (with its '.', '-', '+' and 'e')
/// becomes '#', so "stamped 3.2 s in the past" and "stamped 4.1 s in the past" are one reason
/// while different problems, frames or fields stay apart.
inline std::string reasonKey(const std::string& reason) {
  std::string key;
  bool in_number = false;
  for (std::size_t i = 0; i < reason.size(); ++i) {
    const char c = reason[i];
    const bool digit = c >= '0' && c <= '9';
    const bool part = digit || (in_number && (c == '.' || c == 'e' || c == '-' || c == '+'));
    if (part && !in_number) key += '#';
    else if (!part) key += c;
    in_number = part;
  }
  return key;
}

/// Throttled per reason: each reason (a key, e.g. reasonKey(text), so that numbers in the
/// message do not make it new) is let through at once the first time, then at most once per
/// period, however the reasons interleave. Thread-safe.
class PerReasonThrottle {
 public:
  explicit PerReasonThrottle(double period_s = 5.0) : period_(period_s) {}

  /// True when a message of reason `key` should be logged now.
  bool pass(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    const auto it = last_.find(key);
    if (it != last_.end() && now - it->second < period_) return false;
    last_[key] = now;
    return true;
  }

 private:
  std::mutex mutex_;
  ros::WallDuration period_;
  std::map<std::string, ros::WallTime> last_;
};

}  // namespace am_mapping::ros_util
