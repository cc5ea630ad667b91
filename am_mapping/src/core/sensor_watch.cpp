#include "am_mapping/sensor_watch.h"

#include <algorithm>
#include <sstream>

namespace am_mapping {

const char* toString(SensorState s) {
  switch (s) {
    case SensorState::kOk: return "OK";
    case SensorState::kWaiting: return "WAITING";
    case SensorState::kTimeout: return "TIMEOUT";
    case SensorState::kDropping: return "DROPPING";
  }
  return "?";
}

void SensorWatch::received(double now) {
  any_received_ = true;
  last_received_ = now;
}

void SensorWatch::inserted(double now, double stamp) {
  last_stamp_ = any_inserted_ ? std::max(last_stamp_, stamp) : stamp;
  any_inserted_ = true;
  last_inserted_ = now;
  ++inserted_;
}

void SensorWatch::dropped(double now, const std::string& reason) {
  any_dropped_ = true;
  last_dropped_ = now;
  drop_reason_ = reason;
  ++dropped_;
}

SensorReport SensorWatch::report(double now) const {
  SensorReport r;
  r.inserted = inserted_;
  r.dropped = dropped_;
  r.last_cloud_age = any_inserted_ ? now - last_stamp_ : -1.0;
  std::ostringstream why;
  if (recent(any_inserted_, last_inserted_, now)) {
    r.state = SensorState::kOk;
  } else if (!any_received_) {
    r.state = SensorState::kWaiting;
    why << "no cloud received yet";
  } else if (recent(any_dropped_, last_dropped_, now) && (!any_inserted_ || last_dropped_ >= last_inserted_)) {
    r.state = SensorState::kDropping;
    why << "every cloud of the last " << timeout_ << " s was refused, the last: " << drop_reason_;
  } else if (!any_inserted_ && !any_dropped_) {
    r.state = SensorState::kWaiting;
    why << "the first clouds are not processed yet";
  } else {
    r.state = SensorState::kTimeout;
    if (any_inserted_) why << "no cloud inserted for " << (now - last_inserted_) << " s (sensor_timeout " << timeout_ << " s)";
    else why << "no cloud inserted yet, the last arrived " << (now - last_received_) << " s ago";
  }
  r.reason = why.str();
  return r;
}

}  // namespace am_mapping
