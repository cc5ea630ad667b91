#include "am_planning/planner/live_tuning.h"

#include "am_planning/safety/live_envelope.h"

namespace am_planning {

PlannerTuning tuningOf(const PlannerConfig& config) {
  PlannerTuning t;
  t.weight_jerk = config.weights.jerk;
  t.weight_yaw_rate = config.weights.yaw_rate;
  t.weight_joint_rate = config.weights.joint_rate;
  t.weight_time = config.weights.time;
  t.safety_margin_m = config.safety_margin;
  t.audit_separation_m = config.audit.separation_m;
  t.max_solve_time_s = config.max_solve_time_s;
  return t;
}

PlannerConfig tunedConfig(const PlannerConfig& base, const PlannerTuning& tuning, const DynamicLimits& envelope,
                          std::string* why) {
  PlannerConfig c = base;
  c.weights.jerk = tuning.weight_jerk;
  c.weights.yaw_rate = tuning.weight_yaw_rate;
  c.weights.joint_rate = tuning.weight_joint_rate;
  c.weights.time = tuning.weight_time;
  c.safety_margin = tuning.safety_margin_m;
  c.audit.separation_m = tuning.audit_separation_m;
  c.max_solve_time_s = tuning.max_solve_time_s;
  c.limits = tighterOf(base.limits, envelope);
  *why = c.validate();
  return c;
}

}  // namespace am_planning
