#include "am_planning/ros/tuning_messages.h"

#include <cmath>
#include <sstream>

namespace am_planning::ros_conv {

am_msgs::Envelope envelopeToMsg(const DynamicLimits& loaded, const DynamicLimits& live, const ros::Time& stamp) {
  am_msgs::Envelope m;
  m.header.stamp = stamp;
  for (int i = 0; i < 3; ++i) {
    m.v_max[i] = live.v_max(i);
    m.a_max[i] = live.a_max(i);
    m.loaded_v_max[i] = loaded.v_max(i);
    m.loaded_a_max[i] = loaded.a_max(i);
  }
  m.yaw_rate_max = live.yaw_rate_max;
  m.loaded_yaw_rate_max = loaded.yaw_rate_max;
  m.joint_rate_max = {live.joint_rate_max(0), live.joint_rate_max(1)};
  return m;
}

bool envelopeFromMsg(const am_msgs::Envelope& msg, const DynamicLimits& fallback, DynamicLimits* live,
                     std::string* why) {
  DynamicLimits l = fallback;
  for (int i = 0; i < 3; ++i) {
    l.v_max(i) = msg.v_max[i];
    l.a_max(i) = msg.a_max[i];
  }
  l.yaw_rate_max = msg.yaw_rate_max;
  if (static_cast<int>(msg.joint_rate_max.size()) == fallback.joint_rate_max.size())
    l.joint_rate_max = Eigen::Map<const Eigen::VectorXd>(msg.joint_rate_max.data(), fallback.joint_rate_max.size());
  const bool ok = (l.v_max.array() > 0.0).all() && (l.a_max.array() > 0.0).all() && l.v_max.allFinite() &&
                  l.a_max.allFinite() && std::isfinite(l.yaw_rate_max) && l.yaw_rate_max > 0.0 &&
                  l.joint_rate_max.allFinite() && (l.joint_rate_max.array() > 0.0).all();
  if (!ok) {
    *why = "envelope with a non-finite or non-positive limit (" + limitsText(l) + ")";
    return false;
  }
  *live = l;
  return true;
}

am_msgs::TuningStatus tuningStatus(bool accepted, const std::string& reason, const ros::Time& stamp) {
  am_msgs::TuningStatus m;
  m.header.stamp = stamp;
  m.accepted = accepted;
  m.reason = reason;
  return m;
}

std::string limitsText(const DynamicLimits& l) {
  std::ostringstream s;
  s << "v_max [" << l.v_max.transpose() << "] m/s, a_max [" << l.a_max.transpose() << "] m/s^2, yaw_rate_max "
    << l.yaw_rate_max << " rad/s";
  return s.str();
}

}  // namespace am_planning::ros_conv
