#include "am_planning/online/receding_horizon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace am_planning {

std::string RecedingHorizonConfig::validate() const {
  std::ostringstream why;
  if (!(replan_period_s > 0.0 && replan_period_s <= 0.2))
    why << "replan_period_s must be in (0, 0.2] s (replans at >= 5 Hz; got " << replan_period_s << "); ";
  if (!(lead_time_s > 0.0 && lead_time_s < 2.0)) why << "lead_time_s must be in (0, 2) s (got " << lead_time_s << "); ";
  if (!(stall_timeout_s > 0.0)) why << "stall_timeout_s must be > 0 s (got " << stall_timeout_s << "); ";
  if (!(progress_m > 0.0)) why << "progress_m must be > 0 m (got " << progress_m << "); ";
  if (!(approach_timeout_s > 0.0)) why << "approach_timeout_s must be > 0 s (got " << approach_timeout_s << "); ";
  if (goal_occupied_confirmations < 1) why << "goal_occupied_confirmations must be >= 1; ";
  if (!(near_unknown_radius_m >= 0.0 && near_unknown_radius_m <= 10.0))
    why << "near_unknown_radius_m must be in [0, 10] m (got " << near_unknown_radius_m << "); ";
  if (!(near_keep_goal_m >= 0.0)) why << "near_keep_goal_m must be >= 0 m (got " << near_keep_goal_m << "); ";
  why << commit.validate();
  return why.str();
}

const char* toString(OnlineOutcome outcome) {
  switch (outcome) {
    case OnlineOutcome::kActive:
      return "active";
    case OnlineOutcome::kCommittedToGoal:
      return "committed to the goal";
    case OnlineOutcome::kGoalOccupied:
      return "goal occupied";
    case OnlineOutcome::kNoProgress:
      return "no progress";
  }
  return "unknown";
}

RecedingHorizon::RecedingHorizon(const RobotConfig& robot, const RecedingHorizonConfig& config)
    : robot_(robot), config_(config) {}

void RecedingHorizon::start(uint32_t goal_id, const EeGoal& goal, double now) {
  goal_id_ = goal_id;
  goal_ = goal;
  active_ = true;
  best_stop_distance_m_ = std::numeric_limits<double>::infinity();
  stall_clock_s_ = now;
  approach_clock_s_ = now;
  has_stop_ = false;
  occupied_count_ = 0;
  replans_ = 0;
}

PlanResult RecedingHorizon::planOptimistic(const CoupledPlanner& planner, const PlanRequest& request,
                                           const am_mapping::OccupancyMap& map) const {
  if (config_.near_unknown_radius_m > 0.0) {
    am_mapping::OccupancyMap near(map);
    near.markUnknownOccupiedNear(request.start.position, config_.near_unknown_radius_m, request.goal.position,
                                 config_.near_keep_goal_m);
    PlanResult r = planner.plan(request, near);
    if (r.ok()) return r;
  }
  return planner.plan(request, map);
}

OnlineStep RecedingHorizon::replan(const CoupledPlanner& planner, const StartState& start, double t0,
                                   const am_mapping::OccupancyMap& map) {
  OnlineStep step;
  step.t0 = t0;
  step.map_revision = map.revision();
  ++replans_;
  PlanRequest request;
  request.start = start;
  // A stopping tail may end a hair outside a joint limit (it brakes the rate, not the angle):
  // the planner refuses such a start, so clamp excursions of up to 1 mrad.
  for (int j = 0; j < 2; ++j) {
    const double lo = robot_.joint_min(j), hi = robot_.joint_max(j), q = request.start.joints(j);
    if (q < lo && q > lo - 1e-3) request.start.joints(j) = lo;
    if (q > hi && q < hi + 1e-3) request.start.joints(j) = hi;
  }
  request.goal = goal_;
  step.plan = planOptimistic(planner, request, map);
  const double solve_s = step.plan.stats.total_time_ms / 1000.0;
  std::rotate(recent_solve_s_, recent_solve_s_ + 1, recent_solve_s_ + 4);
  recent_solve_s_[3] = solve_s;
  lead_estimate_s_ = 1.5 * *std::max_element(recent_solve_s_, recent_solve_s_ + 4);
  if (!step.plan.ok()) {
    const bool occupied = step.plan.status == PlanStatus::kGoalInCollision;
    occupied_count_ = occupied ? occupied_count_ + 1 : 0;
    if (occupied && occupied_count_ >= config_.goal_occupied_confirmations) step.outcome = OnlineOutcome::kGoalOccupied;
    step.reason = std::string("replan failed: ") + toString(step.plan.status) + ": " + step.plan.reason;
    return step;
  }
  occupied_count_ = 0;
  step.commitment = commitToKnownFree(robot_, step.plan.trajectory, *map.blockedGrid(), planner.config().limits,
                                      config_.commit);
  step.commit = step.commitment.ok;
  if (step.commitment.whole_plan) step.outcome = OnlineOutcome::kCommittedToGoal;
  step.reason = step.commitment.reason;
  return step;
}

void RecedingHorizon::recordLatency(double seconds) {
  recent_solve_s_[3] = std::max(recent_solve_s_[3], seconds);
  lead_estimate_s_ = 1.5 * *std::max_element(recent_solve_s_, recent_solve_s_ + 4);
}

void RecedingHorizon::accept(const OnlineStep& step) {
  if (!step.commit) return;
  committed_ = step.commitment.trajectory;
  committed_start_ = step.t0;
  const CoupledState stop = committed_.sample(robot_, committed_.duration());
  const double d = (stop.ee_position - goal_.position).norm();
  if (d < best_stop_distance_m_ - config_.progress_m || !std::isfinite(best_stop_distance_m_)) {
    best_stop_distance_m_ = d;
    approach_clock_s_ = step.t0;
  }
  // Progress = a commit that moves the robot somewhere else: it is not stopped until the end of
  // that commit. Detours that lead away from the goal for a while are progress too.
  if (!has_stop_ || (stop.position - last_stop_).norm() > config_.progress_m) {
    has_stop_ = true;
    last_stop_ = stop.position;
    stall_clock_s_ = std::max(stall_clock_s_, step.t0 + committed_.duration());
  }
}

OnlineOutcome RecedingHorizon::check(double now, std::string* why) const {
  if (!active_) return OnlineOutcome::kActive;
  const double idle = now - stall_clock_s_, wandering = now - approach_clock_s_;
  if (idle <= config_.stall_timeout_s && wandering <= config_.approach_timeout_s) return OnlineOutcome::kActive;
  if (why) {
    std::ostringstream s;
    if (idle > config_.stall_timeout_s)
      s << "no committed progress for " << idle << " s (stall_timeout " << config_.stall_timeout_s << " s)";
    else
      s << "no committed stop nearer the goal for " << wandering << " s (approach_timeout "
        << config_.approach_timeout_s << " s)";
    s << ": the nearest committed stop leaves the end-effector " << best_stop_distance_m_ << " m from the goal";
    *why = s.str();
  }
  return OnlineOutcome::kNoProgress;
}

}  // namespace am_planning
