// The planner values a lab tunes while the robot hovers (issue 21, dynamic_reconfigure): cost
// weights, clearance margins and the time-allocation / solve-time settings. A change is
// validated as a whole by PlannerConfig::validate() and applies to the next plan only.
// ROS-free. Units: metres, seconds; weights dimensionless (CostWeights).
#pragma once

#include <string>

#include "am_planning/planner/planner.h"

namespace am_planning {

struct PlannerTuning {
  double weight_jerk{10.0};        ///< CostWeights::jerk, on integral |x'''|^2 dt
  double weight_yaw_rate{10.0};    ///< CostWeights::yaw_rate, on integral psi'^2 dt
  double weight_joint_rate{10.0};  ///< CostWeights::joint_rate, on integral |theta'|^2 dt
  double weight_time{1.0};         ///< CostWeights::time, on T: the time allocation's trade-off (> 0)
  double safety_margin_m{0.0};     ///< m, PlannerConfig::safety_margin (hull to every corridor face)
  double audit_separation_m{0.0};  ///< m, PlannerConfig::audit.separation_m (hull to the true geometry)
  double max_solve_time_s{2.0};    ///< s, PlannerConfig::max_solve_time_s (wall clock of one plan)
};

/// The tunable values of `config`.
PlannerTuning tuningOf(const PlannerConfig& config);

/// `base` with `tuning` applied; its limits the tighter of base's and `envelope` (the bridge's
/// live envelope). Sets *why to PlannerConfig::validate()'s reason when the result is invalid
/// (the caller then keeps what it had), else clears it.
PlannerConfig tunedConfig(const PlannerConfig& base, const PlannerTuning& tuning, const DynamicLimits& envelope,
                          std::string* why);

}  // namespace am_planning
