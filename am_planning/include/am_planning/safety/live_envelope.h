// The bridge's safety envelope changed while the stack runs (issue 21, dynamic_reconfigure):
// it may be tightened, never loosened beyond the limits loaded at start, and the planner plans
// within the tighter of its own limits and the live envelope. ROS-free. Units: m/s, m/s^2, rad/s.
#pragma once

#include <string>

#include "am_planning/model/plan_request.h"

namespace am_planning {

/// Empty when `live` is a valid tightening of `loaded`: every per-axis velocity and
/// acceleration limit and the yaw-rate limit finite, > 0 and <= the loaded one (joint rates are
/// not live: they must equal the loaded ones). Else the reason, naming each offending field.
std::string checkTightening(const DynamicLimits& loaded, const DynamicLimits& live);

/// The element-wise tighter of two sets of limits (what a plan must keep to satisfy both).
DynamicLimits tighterOf(const DynamicLimits& a, const DynamicLimits& b);

}  // namespace am_planning
