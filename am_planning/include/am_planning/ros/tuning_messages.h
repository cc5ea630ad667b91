// Messages of live tuning (issue 21): the bridge's envelope (am_msgs/Envelope) and the answer
// to a dynamic_reconfigure change (am_msgs/TuningStatus), shared by the bridge and planning
// nodelets.
#pragma once

#include <am_msgs/Envelope.h>
#include <am_msgs/TuningStatus.h>
#include <ros/time.h>

#include <string>

#include "am_planning/model/plan_request.h"

namespace am_planning::ros_conv {

am_msgs::Envelope envelopeToMsg(const DynamicLimits& loaded, const DynamicLimits& live, const ros::Time& stamp);

/// The live limits of `msg`; false (and *why) when a field is missing, non-finite or <= 0.
/// Joint rates: the message's when it has `joints` of them, else `fallback`'s.
bool envelopeFromMsg(const am_msgs::Envelope& msg, const DynamicLimits& fallback, DynamicLimits* live, std::string* why);

am_msgs::TuningStatus tuningStatus(bool accepted, const std::string& reason, const ros::Time& stamp);

/// "v_max [x y z] m/s, a_max [...] m/s^2, yaw_rate_max r rad/s": for logs and statuses.
std::string limitsText(const DynamicLimits& l);

}  // namespace am_planning::ros_conv
