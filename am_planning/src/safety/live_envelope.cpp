#include "am_planning/safety/live_envelope.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace am_planning {
namespace {

/// Appends to `why` when `live` is not a tightening of `loaded` for the field `name`.
void checkOne(std::ostringstream& why, const char* name, double loaded, double live) {
  if (!(std::isfinite(live) && live > 0.0))
    why << name << " must be finite and > 0 (got " << live << "); ";
  else if (live > loaded * (1.0 + 1e-12))
    why << name << " = " << live << " would loosen the envelope beyond the " << loaded
        << " loaded at start (it can only be tightened live); ";
}

}  // namespace

std::string checkTightening(const DynamicLimits& loaded, const DynamicLimits& live) {
  std::ostringstream why;
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    checkOne(why, (std::string("v_max_") + axis[i]).c_str(), loaded.v_max(i), live.v_max(i));
    checkOne(why, (std::string("a_max_") + axis[i]).c_str(), loaded.a_max(i), live.a_max(i));
  }
  checkOne(why, "yaw_rate_max", loaded.yaw_rate_max, live.yaw_rate_max);
  if (live.joint_rate_max != loaded.joint_rate_max) why << "joint_rate_max is set in YAML only; ";
  return why.str();
}

DynamicLimits tighterOf(const DynamicLimits& a, const DynamicLimits& b) {
  DynamicLimits t;
  t.v_max = a.v_max.cwiseMin(b.v_max);
  t.a_max = a.a_max.cwiseMin(b.a_max);
  t.yaw_rate_max = std::min(a.yaw_rate_max, b.yaw_rate_max);
  t.joint_rate_max = a.joint_rate_max.cwiseMin(b.joint_rate_max);
  return t;
}

}  // namespace am_planning
