// The health of the point-cloud input of a map built in flight: has a cloud been inserted
// lately, are clouds arriving but refused, has the sensor gone silent. ROS-free (std only);
// times are seconds on one clock (the caller's ROS time). Not thread-safe by itself.
#pragma once

#include <cstdint>
#include <string>

namespace am_mapping {

/// Values equal am_msgs/SensorStatus's constants.
enum class SensorState : uint8_t {
  kOk = 0,        ///< a cloud was inserted within the timeout
  kWaiting = 1,   ///< no cloud received yet (or the first ones still queued)
  kTimeout = 2,   ///< none inserted within the timeout, and none arriving
  kDropping = 3,  ///< clouds arrive, but each one within the timeout was refused
};

const char* toString(SensorState s);

struct SensorReport {
  SensorState state{SensorState::kWaiting};
  std::string reason;            ///< empty when kOk
  double last_cloud_age{-1.0};   ///< s, now - stamp of the newest inserted cloud; -1: none
  uint32_t inserted{0};
  uint32_t dropped{0};
};

class SensorWatch {
 public:
  /// timeout_s: a cloud must be inserted at least this often (s, > 0).
  explicit SensorWatch(double timeout_s) : timeout_(timeout_s) {}

  void received(double now);
  /// A cloud stamped `stamp` was inserted at `now`.
  void inserted(double now, double stamp);
  void dropped(double now, const std::string& reason);
  /// The state at `now`. An event later than `now` (the clock jumped back) counts as old.
  SensorReport report(double now) const;

 private:
  bool recent(bool happened, double t, double now) const { return happened && t <= now && now - t <= timeout_; }

  double timeout_;
  bool any_received_{false}, any_inserted_{false}, any_dropped_{false};
  double last_received_{0.0}, last_inserted_{0.0}, last_stamp_{0.0}, last_dropped_{0.0};
  std::string drop_reason_;
  uint32_t inserted_{0}, dropped_{0};
};

}  // namespace am_mapping
