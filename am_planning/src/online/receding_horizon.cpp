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
  if (!(max_solve_time_s > 0.0 && max_solve_time_s <= 60.0))
    why << "max_solve_time_s must be in (0, 60] s (got " << max_solve_time_s << "); ";
  if (!(rest_max_solve_time_s >= max_solve_time_s && rest_max_solve_time_s <= 60.0))
    why << "rest_max_solve_time_s must be in [max_solve_time_s, 60] s (got " << rest_max_solve_time_s << "); ";
  if (!(near_keep_goal_m >= 0.0)) why << "near_keep_goal_m must be >= 0 m (got " << near_keep_goal_m << "); ";
  if (!(heading_weight >= 0.0 && heading_weight < 1e6))
    why << "heading_weight must be in [0, 1e6) (got " << heading_weight << "); ";
  if (!(plan_margin_m >= 0.0 && plan_margin_m <= 0.5))
    why << "plan_margin_m must be in [0, 0.5] m (got " << plan_margin_m << "); ";
  if (!(keep_route_m < 100.0)) why << "keep_route_m must be < 100 m (got " << keep_route_m << "); ";
  if (look_turns < 0) why << "look_turns must be >= 0 (got " << look_turns << "); ";
  if (!(look_min_turn_rad > 0.0 && look_min_turn_rad < M_PI))
    why << "look_min_turn_rad must be in (0, pi) rad (got " << look_min_turn_rad << "); ";
  why << view.validate();
  if (!(look_view_margin_rad >= 0.0 && look_view_margin_rad < 0.25 * view.h_fov_rad &&
        look_view_margin_rad < 0.25 * (view.v_max_rad - view.v_min_rad)))
    why << "look_view_margin_rad must be in [0, a quarter of the view's span) rad (got " << look_view_margin_rad << "); ";
  if (!(look_back_max_m >= 0.0 && look_back_max_m <= 3.0))
    why << "look_back_max_m must be in [0, 3] m (got " << look_back_max_m << "); ";
  if (!(arrive_tolerance_m >= 0.0 && arrive_tolerance_m <= 0.1))
    why << "arrive_tolerance_m must be in [0, 0.1] m (got " << arrive_tolerance_m << "); ";
  if (!(arrive_direction_tol_rad >= 0.0 && arrive_direction_tol_rad <= 0.2))
    why << "arrive_direction_tol_rad must be in [0, 0.2] rad (got " << arrive_direction_tol_rad << "); ";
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

namespace {
/// The robot holds still at `s`: it can wait for a plan.
bool atRest(const StartState& s) {
  return s.velocity.norm() < 0.02 && std::abs(s.yaw_rate) < 1e-3 && s.joint_rates.norm() < 1e-3;
}
}  // namespace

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
  has_route_ = false;
  margin_retry_.reset();
  grown_retry_.reset();
  near_retry_.reset();
  looks_ = looks_total_ = 0;
  look_until_s_ = viewpoint_until_s_ = -1.0;
  viewed_cells_.clear();
}

PlanResult RecedingHorizon::planOptimistic(const CoupledPlanner& planner, double cap_s, double t0,
                                           const PlanRequest& request, const am_mapping::OccupancyMap& map) {
  // The attempts share the cap: the replan as a whole keeps to it (a retry with the whole cap
  // again made late replans), each taking an equal part of what the ones before it left (a
  // first that takes it all leaves its fallbacks nothing); stats.total_time_ms is their sum.
  double spent_ms = 0.0;
  // A map whose plan failed waits before it is tried again (RetryBackoff): a plan through a gap
  // narrower than the growth, or out of a start boxed in by unknown space, fails there at its
  // share of the cap again and again, a third or a half of every replan lost.
  const bool near_map = config_.near_unknown_radius_m > 0.0;
  const bool grown = near_map && config_.plan_keeps_commit_margin && grown_retry_.ready(t0);
  const bool near = near_map && near_retry_.ready(t0);
  int attempts_left = 1 + int(near) + int(grown);
  auto attempt = [&](const am_mapping::OccupancyMap& m) {
    const double share_s = (cap_s - 1e-3 * spent_ms) / std::max(1, attempts_left--);
    PlanResult r = planner.forReplan(std::max(0.01, share_s), config_.heading_weight).plan(request, m);
    spent_ms += r.stats.total_time_ms;
    r.stats.total_time_ms = spent_ms;
    return r;
  };
  auto tryOn = [&](const am_mapping::OccupancyMap& m, RetryBackoff* retry) {
    PlanResult r = attempt(m);
    if (r.ok()) retry->helped();
    else retry->failed(t0);
    return r;
  };
  auto done = [&](const PlanResult& r) { return r.ok() || cap_s - 1e-3 * spent_ms <= 0.01; };
  if (near || grown) {
    // A view, not a copy: copying the tree was most of a replan's time with a lidar's map.
    const auto near_view = map.withUnknownOccupiedNear(request.start.position, config_.near_unknown_radius_m,
                                                       request.goal.position, config_.near_keep_goal_m);
    if (grown) {
      // Cells grown by the commitment's margin: a plan that grazes an obstacle seen is
      // committed only up to there (cube growth by the margin = whole cells at the margin).
      const int cells = int(std::ceil(config_.commit.margin_m / map.resolution() - 1e-9));
      PlanResult r = tryOn(*near_view->withOccupiedGrown(cells, request.goal.position, config_.near_keep_goal_m),
                           &grown_retry_);
      if (done(r)) return r;
    }
    if (near) {
      PlanResult r = tryOn(*near_view, &near_retry_);
      if (done(r)) return r;
    }
  }
  return attempt(map);
}

OnlineStep RecedingHorizon::replan(const CoupledPlanner& planner, const StartState& start, double t0,
                                   const am_mapping::OccupancyMap& map) {
  OnlineStep step;
  step.t0 = t0;
  step.map_revision = map.revision();
  ++replans_;
  if (t0 < viewpoint_until_s_) {  // nothing replaces a move to look: the sensor looks from its end
    step.planned = false;
    step.reason = "moving to look";
    return step;
  }
  PlanRequest request;
  request.start = start;
  // A stopping tail may end a hair outside a joint limit (it brakes the rate, not the angle):
  // the planner refuses such a start, so clamp excursions of up to 1 mrad.
  for (int j = 0; j < robot_.dof(); ++j) {
    const ChainJoint& joint = robot_.arm.joints[static_cast<size_t>(j)];
    const double lo = joint.lower, hi = joint.upper, q = request.start.joints(j);
    if (q < lo && q > lo - 1e-3) request.start.joints(j) = lo;
    if (q > hi && q < hi + 1e-3) request.start.joints(j) = hi;
  }
  request.goal = goal_;
  const double cap = atRest(start) ? config_.rest_max_solve_time_s : config_.max_solve_time_s;
  step.plan = planOptimistic(planner, cap, t0, request, map);
  const double solve_s = step.plan.stats.total_time_ms / 1000.0;
  std::rotate(recent_solve_s_, recent_solve_s_ + 1, recent_solve_s_ + 4);
  recent_solve_s_[3] = solve_s;
  lead_estimate_s_ = 1.5 * *std::max_element(recent_solve_s_, recent_solve_s_ + 4);
  if (!step.plan.ok()) {
    const bool occupied = step.plan.status == PlanStatus::kGoalInCollision;
    occupied_count_ = occupied ? occupied_count_ + 1 : 0;
    if (occupied && occupied_count_ >= config_.goal_occupied_confirmations) step.outcome = OnlineOutcome::kGoalOccupied;
    step.reason = std::string("replan failed: ") + toString(step.plan.status) + ": " + step.plan.reason;
    // A failed (often: late) replan need not waste the route flown now: it may commit further
    // on the grown map.
    if (step.outcome == OnlineOutcome::kActive) considerKeepingRoute(start, map, planner.config().limits, &step);
    return step;
  }
  occupied_count_ = 0;
  step.commitment = commitToKnownFree(robot_, step.plan.trajectory, *map.blockedGrid(), planner.config().limits,
                                      config_.commit);
  // The second plan gets what the first left of the cap: the replan as a whole keeps to it.
  const double left_s = std::max(0.01, cap - solve_s);
  considerMarginPlan(planner.forReplan(left_s, config_.heading_weight, config_.plan_margin_m), request, map, &step);
  step.commit = step.commitment.ok;
  if (step.commitment.whole_plan) step.outcome = OnlineOutcome::kCommittedToGoal;
  if (step.reason.empty()) step.reason = step.commitment.reason;
  considerKeepingRoute(start, map, planner.config().limits, &step);
  considerLook(start, map, planner.config().limits, &step);
  considerArrival(&step);
  return step;
}

void RecedingHorizon::considerMarginPlan(const CoupledPlanner& margin_planner, const PlanRequest& request,
                                         const am_mapping::OccupancyMap& map, OnlineStep* step) {
  const Commitment& c = step->commitment;
  // Only where the plan grazes an obstacle seen: the commitment grows every occupied cell by
  // commit.margin_m, the planner keeps only its own margin to it, so such a plan is cut short
  // at every obstacle it passes, and from rest it would be cut at once, again and again.
  if (config_.plan_margin_m <= 0.0 || c.whole_plan || c.t_first_contact < 0.0 || !map.isOccupied(c.contact_cell))
    return;
  if (!margin_retry_.ready(step->t0)) return;  // one that did not help waits (RetryBackoff)
  PlanResult wide = margin_planner.plan(request, map);
  // Both solves are the replan's, whichever plan it keeps.
  const double both_ms = step->plan.stats.total_time_ms + wide.stats.total_time_ms;
  step->plan.stats.total_time_ms = wide.stats.total_time_ms = both_ms;
  if (!wide.ok()) return margin_retry_.failed(step->t0);
  Commitment wc = commitToKnownFree(robot_, wide.trajectory, *map.blockedGrid(), margin_planner.config().limits,
                                    config_.commit);
  if (!wc.ok || (c.ok && !wc.whole_plan && wc.t_commit <= c.t_commit)) return margin_retry_.failed(step->t0);
  margin_retry_.helped();
  step->plan = std::move(wide);
  step->commitment = std::move(wc);
  step->reason = "planned again with margin " + std::to_string(config_.plan_margin_m) + " m (the first plan grazed an "
                 "occupied cell); " + step->commitment.reason;
  if (step->commitment.whole_plan) step->outcome = OnlineOutcome::kCommittedToGoal;
}

namespace {
/// m, how far the stop of commitment `c` leaves the end-effector from `goal` (inf: none).
double stopDistance(const RobotConfig& robot, const Commitment& c, const Eigen::Vector3d& goal) {
  if (!c.ok) return std::numeric_limits<double>::infinity();
  return (c.trajectory.sample(robot, c.trajectory.duration()).ee_position - goal).norm();
}

/// m, how far the stop of commitment `c` is from `start` (0: none).
double stopMove(const Commitment& c, const StartState& start) {
  if (!c.ok) return 0.0;
  return (c.trajectory.position.evaluate(c.trajectory.duration()) - start.position).norm();
}
}  // namespace

void RecedingHorizon::considerKeepingRoute(const StartState& start, const am_mapping::OccupancyMap& map,
                                           const DynamicLimits& limits, OnlineStep* step) const {
  if (config_.keep_route_m < 0.0 || !has_route_ || step->outcome == OnlineOutcome::kCommittedToGoal) return;
  const double t = step->t0 - route_start_;
  if (t <= 0.0 || t >= route_.duration() - 1e-3) return;
  // The old route continues from here only while the reference is still on it (not yet on a
  // stopping tail): the same state within a hair.
  const CoupledState s = route_.sample(robot_, t);
  if ((s.position - start.position).norm() > 1e-3 || (s.velocity - start.velocity).norm() > 1e-3 ||
      std::abs(s.yaw - start.yaw) > 1e-3)
    return;
  CoupledTrajectory rest{route_.position.tailFrom(t), route_.yaw.tailFrom(t), route_.joints.tailFrom(t)};
  // An obstacle seen since on the rest of the route: the new plan it is. A choice between
  // routes, not a safety check (the commitment below is one), so every 0.1 s, not every
  // commit_dt along the whole rest of the route (several seconds of it).
  constexpr double kRouteCheckDtS = 0.1;
  if (firstBlockedContact(robot_, rest, 0.0, rest.duration(), *map.occupancyGrid(), kRouteCheckDtS, 0.0).collides)
    return;
  Commitment old = commitToKnownFree(robot_, rest, *map.blockedGrid(), limits, config_.commit);
  if (stopMove(old, start) <= config_.progress_m && stopMove(step->commitment, start) > config_.progress_m) return;
  const double d_new = stopDistance(robot_, step->commitment, goal_.position);
  const double d_old = stopDistance(robot_, old, goal_.position);
  if (!old.ok || !(d_old < d_new + config_.keep_route_m)) return;
  step->plan.trajectory = std::move(rest);
  step->commitment = std::move(old);
  step->commit = step->kept_route = true;
  if (step->commitment.whole_plan) step->outcome = OnlineOutcome::kCommittedToGoal;
  step->reason = "kept the route (its stop " + std::to_string(d_old) + " m from the goal, the new plan's " +
                 std::to_string(d_new) + " m); " + step->commitment.reason;
}

CoupledTrajectory lookTrajectory(const StartState& start, double yaw_to, double yaw_rate_max) {
  const double turn = yaw_to - start.yaw, sign = turn < 0.0 ? -1.0 : 1.0;
  const double w = yaw_rate_max / 1.001;  // the rate held: a hair inside the limit
  std::vector<PolynomialSegment> pos, yaw, jnt;
  // One segment of every signal (all of degree 5: the bridge refuses a constant position
  // polynomial), position and joints held; yaw(tau) = y0 + c1 tau + c3 tau^3 + c4 tau^4 + c5 tau^5.
  auto add = [&](double T, double y0, double c1, double c3, double c4, double c5) {
    PolynomialSegment p, y, j;
    p.duration = y.duration = j.duration = T;
    p.coeffs = Eigen::MatrixXd::Zero(3, 6);
    p.coeffs.col(0) = start.position;
    j.coeffs = Eigen::MatrixXd::Zero(start.joints.size(), 6);
    j.coeffs.col(0) = start.joints;
    y.coeffs = Eigen::RowVectorXd::Zero(6);
    y.coeffs << y0, c1, 0.0, c3, c4, c5;
    pos.push_back(p);
    yaw.push_back(y);
    jnt.push_back(j);
  };
  const double Tr = kLookRampS;
  if (std::abs(turn) <= 1.15 * w * Tr) {
    // psi = psi0 + turn (10 u^3 - 15 u^4 + 6 u^5), u = tau / T: rate and acceleration 0 at both
    // ends, peak rate 1.875 |turn| / T at u = 1/2 (shorter than the ramps for a turn this small).
    const double T = std::max(0.2, 1.875 * std::abs(turn) / w);
    add(T, start.yaw, 0.0, 10.0 * turn / std::pow(T, 3), -15.0 * turn / std::pow(T, 4), 6.0 * turn / std::pow(T, 5));
  } else {
    // Rate s w (3u^2 - 2u^3) up over Tr (u = tau / Tr; the yaw turns s w Tr / 2), s w held for
    // Tc, then s w (1 - 3u^2 + 2u^3) down over Tr: acceleration 0 at both ends and at the joins.
    const double sw = sign * w, Tc = std::abs(turn) / w - Tr;
    const double y1 = start.yaw + 0.5 * sw * Tr, y2 = y1 + sw * Tc;
    add(Tr, start.yaw, 0.0, sw / (Tr * Tr), -0.5 * sw / (Tr * Tr * Tr), 0.0);
    add(Tc, y1, sw, 0.0, 0.0, 0.0);
    add(Tr, y2, sw, -sw / (Tr * Tr), 0.5 * sw / (Tr * Tr * Tr), 0.0);
  }
  return CoupledTrajectory{PiecewisePolynomial(pos), PiecewisePolynomial(yaw), PiecewisePolynomial(jnt)};
}

bool RecedingHorizon::contactOutOfView(const StartState& start, const Commitment& c) const {
  if (config_.view.allRound() || c.t_first_contact < 0.0) return false;
  return !config_.view.narrowed(config_.look_view_margin_rad).sees(c.contact_cell, start.position, start.yaw);
}

bool RecedingHorizon::lookTurn(const Eigen::Vector3d& position, double yaw, const Eigen::Vector3d& cell,
                               double* turn) const {
  const Eigen::Vector2d d = (cell - position).head<2>();
  if (config_.view.allRound()) {  // face it
    *turn = std::remainder(std::atan2(d.y(), d.x()) - yaw, 2.0 * M_PI);
    return true;
  }
  // The smallest turn that brings the cell well into view, else just into view; none when no
  // yaw shows it (below a camera's view, say): a turn would not help.
  return config_.view.narrowed(config_.look_view_margin_rad).turnToSee(cell, position, yaw, turn) ||
         config_.view.turnToSee(cell, position, yaw, turn);
}

void RecedingHorizon::considerArrival(OnlineStep* step) const {
  if (config_.arrive_tolerance_m <= 0.0 || !step->commit || step->look || step->outcome != OnlineOutcome::kActive)
    return;
  const CoupledTrajectory& c = step->commitment.trajectory;
  const CoupledState stop = c.sample(robot_, c.duration());
  const double miss = (stop.ee_position - goal_.position).norm();
  if (miss > config_.arrive_tolerance_m) return;
  const Eigen::Vector3d& a = stop.ee_direction;
  if (goal_.mode == DirectionMode::kFixed &&
      std::acos(std::clamp(a.dot(goal_.direction.normalized()), -1.0, 1.0)) > config_.arrive_direction_tol_rad)
    return;
  if (goal_.mode == DirectionMode::kRange &&
      ((a - goal_.direction_min).minCoeff() < -1e-3 || (goal_.direction_max - a).minCoeff() < -1e-3))
    return;
  step->outcome = OnlineOutcome::kCommittedToGoal;
  std::ostringstream why;
  why << "its stop leaves the end-effector " << miss << " m from the goal (arrive_tolerance " << config_.arrive_tolerance_m
      << " m): committed to the goal; " << step->reason;
  step->reason = why.str();
}

void RecedingHorizon::considerLook(const StartState& start, const am_mapping::OccupancyMap& map,
                                   const DynamicLimits& limits, OnlineStep* step) {
  if (config_.look_turns == 0 || step->outcome == OnlineOutcome::kCommittedToGoal) return;
  // A move is taken over a look (and replaces a turn flown now), unless it heads for a cell the
  // sensor cannot see from here: it would stop there, unseen, and the turn is what shows it.
  const CoupledTrajectory& c = step->commitment.trajectory;
  const bool moves = step->commit && (c.position.evaluate(c.duration()) - start.position).norm() > config_.progress_m;
  const bool out_of_view = contactOutOfView(start, step->commitment);
  const bool blind = out_of_view && (atRest(start) || step->t0 < look_until_s_);
  if (moves && !blind) return;
  if (step->t0 < look_until_s_) {  // a turn is flown now: keep it (it is what shows the cell)
    step->commit = false;
    step->reason = "turning to look; " + step->reason;
    return;
  }
  if (looks_ >= config_.look_turns || step->commitment.t_first_contact < 0.0) return;
  const Eigen::Vector3d cell = step->commitment.contact_cell;
  if (map.isOccupied(cell)) return;  // an obstacle seen: nothing to look at
  if (!atRest(start)) {
    // Creeping towards a cell it cannot see (each commit an inch further): let the robot come
    // to rest at the end of what it flies, where it can turn or move to look.
    if (!moves && out_of_view && config_.look_back_max_m > 0.0) {
      step->commit = false;
      step->reason = "coming to rest to look; " + step->reason;
    }
    return;
  }
  if (turnToLook(start, map, limits, cell, step) || !out_of_view) return;
  considerViewpoint(start, map, limits, step);
}

bool RecedingHorizon::turnToLook(const StartState& start, const am_mapping::OccupancyMap& map,
                                 const DynamicLimits& limits, const Eigen::Vector3d& cell, OnlineStep* step) const {
  // A cell straight above or below is not brought into view by a turn.
  if ((cell - start.position).head<2>().norm() < 0.3) return false;
  double turn = 0.0;
  if (!lookTurn(start.position, start.yaw, cell, &turn) || std::abs(turn) < config_.look_min_turn_rad) return false;
  for (const double part : {1.0, 0.5, 0.25}) {
    if (std::abs(part * turn) < config_.look_min_turn_rad) break;
    const CoupledTrajectory look = lookTrajectory(start, start.yaw + part * turn, limits.yaw_rate_max);
    Commitment turned = commitWhole(robot_, look, *map.blockedGrid(), config_.commit);
    if (!turned.whole_plan) continue;
    std::ostringstream why;
    why << "turning " << part * turn << " rad in place to look at unknown cell (" << cell.transpose()
        << ") that the plan meets; " << step->reason;
    turned.whole_plan = false;  // a look, not the plan to the goal
    turned.contact_cell = cell;  // the cell it turns to face
    step->commitment = std::move(turned);
    step->commit = step->look = true;
    step->reason = why.str();
    return true;
  }
  return false;
}

void RecedingHorizon::recordLatency(double seconds) {
  recent_solve_s_[3] = std::max(recent_solve_s_[3], seconds);
  lead_estimate_s_ = 1.5 * *std::max_element(recent_solve_s_, recent_solve_s_ + 4);
}

void RecedingHorizon::accept(const OnlineStep& step) {
  if (!step.commit) return;
  committed_ = step.commitment.trajectory;
  committed_start_ = step.t0;
  if (step.look) {  // the view changes until the turn ends: not stalled before then
    ++looks_;
    ++looks_total_;
    look_until_s_ = step.t0 + committed_.duration();
    if (step.look_from_elsewhere) {
      viewpoint_until_s_ = look_until_s_;
      viewed_cells_.push_back(step.commitment.contact_cell);
    }
    stall_clock_s_ = std::max(stall_clock_s_, look_until_s_);
    approach_clock_s_ += committed_.duration();  // nor is it wandering: that clock stops meanwhile
    return;
  }
  look_until_s_ = -1.0;
  route_ = step.plan.trajectory;
  route_start_ = step.t0;
  has_route_ = step.plan.ok() || step.kept_route;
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
    looks_ = 0;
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
