#include "am_planning/execution/setpoint_sampler.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "am_planning/safety/live_envelope.h"

namespace am_planning {

std::string SamplerConfig::validate() const {
  std::ostringstream why;
  if (!(max_start_lag_s >= 0.0 && max_start_lag_s < 10.0))
    why << "max_start_lag_s must be in [0, 10) s (got " << max_start_lag_s << "); ";
  if (!(odom_timeout_s > 0.0 && odom_timeout_s <= 5.0))
    why << "odom_timeout_s must be in (0, 5] s (got " << odom_timeout_s << "); ";
  if (!(joint_state_timeout_s > 0.0 && joint_state_timeout_s <= 5.0))
    why << "joint_state_timeout_s must be in (0, 5] s (got " << joint_state_timeout_s << "); ";
  const std::string guard_why = guard.validate();
  if (!guard_why.empty()) why << "guard: " << guard_why;
  return why.str();
}

namespace {

SamplerConfig validated(SamplerConfig c) {
  const std::string why = c.validate();
  if (!why.empty()) throw std::invalid_argument("SamplerConfig: " + why);
  return c;
}

CoupledState stateOf(const Setpoint& sp) {
  CoupledState s;
  s.position = sp.position;
  s.velocity = sp.velocity;
  s.acceleration = sp.acceleration;
  s.yaw = sp.yaw;
  s.yaw_rate = sp.yaw_rate;
  s.joints = sp.joints;
  s.joint_rates = sp.joint_rates;
  return s;
}

DynamicLimits limitsOf(const TrajectoryGuardConfig& g) {
  DynamicLimits l;
  l.v_max = g.v_max;
  l.a_max = g.a_max;
  l.yaw_rate_max = g.yaw_rate_max;
  l.joint_rate_max = g.joint_rate_max;
  return l;
}

}  // namespace

SetpointSampler::SetpointSampler(SamplerConfig config)
    : config_(validated(std::move(config))), guard_(config_.guard), offer_guard_(config_.guard) {}

DynamicLimits SetpointSampler::loadedLimits() const { return limitsOf(config_.guard); }
DynamicLimits SetpointSampler::liveLimits() const { return limitsOf(offer_guard_.config()); }

std::string SetpointSampler::setLiveLimits(const DynamicLimits& live) {
  const std::string why = checkTightening(loadedLimits(), live);
  if (!why.empty()) return why;
  TrajectoryGuardConfig g = config_.guard;
  g.v_max = live.v_max;
  g.a_max = live.a_max;
  g.yaw_rate_max = live.yaw_rate_max;
  offer_guard_ = TrajectoryGuard(g);
  return "";
}

void SetpointSampler::updateOdometry(const Eigen::Vector3d& position, double yaw, double stamp) {
  odom_position_ = position;
  odom_yaw_ = yaw;
  odom_stamp_ = stamp;
  if (!has_odom_ && !has_hold_) {
    // The first odometry defines the initial hold pose.
    hold_position_ = position;
    hold_yaw_ = yaw;
    has_hold_ = true;
  }
  has_odom_ = true;
}

void SetpointSampler::updateFcuMode(bool offboard) {
  fcu_known_ = true;
  fcu_offboard_ = offboard;
}

void SetpointSampler::updateJoints(const JointVector& joints, double stamp) {
  joint_state_ = joints;
  joint_stamp_ = stamp;
  if (!has_joint_state_ && !has_hold_joints_) {
    hold_joints_ = clampJoints(joints);
    has_hold_joints_ = true;
  }
  has_joint_state_ = true;
}

bool SetpointSampler::stateFresh(double now, std::string* why) const {
  char buf[128];
  if (!has_odom_) {
    *why = "no odometry yet";
    return false;
  }
  const double age = now - odom_stamp_;
  if (age > config_.odom_timeout_s) {
    std::snprintf(buf, sizeof(buf), "odometry stale (older than %.2f s)", config_.odom_timeout_s);
    *why = buf;
    return false;
  }
  if (has_joint_state_ && now - joint_stamp_ > config_.joint_state_timeout_s) {
    std::snprintf(buf, sizeof(buf), "joint states stale (older than %.2f s)", config_.joint_state_timeout_s);
    *why = buf;
    return false;
  }
  return true;
}

JointVector SetpointSampler::clampJoints(const JointVector& q) const {
  return q.cwiseMax(config_.guard.joint_min).cwiseMin(config_.guard.joint_max);
}

std::string SetpointSampler::offerTrajectory(CoupledTrajectory trajectory, uint32_t plan_id, double start, double now) {
  char buf[192];
  if (!std::isfinite(start)) return "trajectory start time is not finite";
  std::string why;
  if (!stateFresh(now, &why)) return why;
  if (fcu_known_ && !fcu_offboard_) return "FCU not in OFFBOARD";
  if (!has_hold_joints_) return "no joint state yet (the arm's pose is unknown)";
  const double lag = now - start;
  if (lag > config_.max_start_lag_s) {
    std::snprintf(buf, sizeof(buf), "trajectory start lies %.2f s in the past (tolerance %.2f s)", lag,
                  config_.max_start_lag_s);
    return buf;
  }
  // The whole trajectory, densely, against the envelope.
  const GuardCheck whole = offer_guard_.checkTrajectory(trajectory);
  if (!whole.ok()) return whole.reason;
  // Continuity: where the new trajectory takes over (its start, or now if it started
  // already), it must match what is commanded then (the active trajectory or the hold),
  // and, from a hold, lie close to where the vehicle is.
  const double takeover = std::max(now, start);
  const CoupledState s_new = trajectory.sample(config_.guard.robot, takeover - start);
  const GuardCheck cont = guard_.checkStart(s_new, commandAt(takeover));
  if (!cont.ok()) return cont.reason;
  const double odom_offset = (s_new.position - odom_position_).norm();
  const bool from_hold = !active_ && !(queued() && takeover >= queue_.front().start);
  if (from_hold && odom_offset > config_.guard.max_start_offset_m) {
    std::snprintf(buf, sizeof(buf), "trajectory starts %.2f m from the odometry position (tolerance %.2f m)",
                  odom_offset, config_.guard.max_start_offset_m);
    return buf;
  }
  if (start > now) {  // takes over at its start; until then the current command goes on
    while (queued() && queue_.back().start >= start) queue_.pop_back();
    queue_.push_back({std::move(trajectory), start, plan_id});
    committed_plan_ = plan_id;
    return "";
  }
  queue_.clear();
  activate(std::move(trajectory), plan_id, start);
  committed_plan_ = plan_id;
  return "";
}

CoupledState SetpointSampler::commandAt(double t) const {
  for (auto it = queue_.rbegin(); it != queue_.rend(); ++it)
    if (t >= it->start) return it->trajectory.sample(config_.guard.robot, t - it->start);
  if (active_) return trajectory_.sample(config_.guard.robot, t - start_);
  CoupledState s;  // the hold: at rest
  s.position = hold_position_;
  s.yaw = hold_yaw_;
  s.joints = hold_joints_;
  s.joint_rates = JointVector::Zero(hold_joints_.size());
  return s;
}

void SetpointSampler::activate(CoupledTrajectory trajectory, uint32_t plan_id, double start) {
  trajectory_ = std::move(trajectory);
  start_ = start;
  plan_id_ = plan_id;
  active_ = true;
  ++activations_;
}

void SetpointSampler::holdAt(const CoupledState& s) {
  hold_position_ = s.position;
  hold_yaw_ = s.yaw;
  hold_joints_ = clampJoints(s.joints);
  has_hold_ = true;
  has_hold_joints_ = true;
}

Setpoint SetpointSampler::sample(double now) {
  if (has_last_ && now < last_time_) timeJumpedBack(now);
  Setpoint sp = compute(now);
  // Never stream a setpoint that jumps from the previous one (those following the vehicle
  // outside OFFBOARD are not flown and exempt).
  if (sp.valid && has_last_ && !sp.follows_vehicle && !last_.follows_vehicle) {
    const bool takeover = sp.tracking && activations_ != last_activations_;
    CoupledState previous = stateOf(last_);
    // A setpoint streamed before the first joint state commanded no joints: none can jump.
    if (!last_.has_joints) previous.joints = sp.joints;
    const GuardCheck step =
        guard_.checkStep(previous, stateOf(sp), now - last_time_, takeover, sp.tracking && last_.tracking);
    if (!step.ok()) {
      ++jumps_refused_;
      if (active_ || queued())
        hold_reason_ = step.reason + ": plan " + std::to_string(active_ ? plan_id_ : queuedId()) + " abandoned";
      else
        hold_reason_ = step.reason + ": holding the previous setpoint";
      holdLastSetpoint();
      sp = compute(now);
    }
  }
  if (sp.valid) {
    last_ = sp;
    last_time_ = now;
    last_activations_ = activations_;
    has_last_ = true;
  }
  return sp;
}

void SetpointSampler::holdLastSetpoint() {
  active_ = false;
  queue_.clear();
  committed_plan_ = 0;
  hold_position_ = last_.position;
  hold_yaw_ = last_.yaw;
  has_hold_ = true;
  if (last_.has_joints) {
    hold_joints_ = last_.joints;
    has_hold_joints_ = true;
  }
}

void SetpointSampler::timeJumpedBack(double now) {
  // The clock went backwards (e.g. a simulated /clock reset): every stored time is in the
  // future. Abandon what was planned on the old clock, hold the last setpoint, and let the
  // inputs count from now (fresh data must arrive within the timeouts of the new clock).
  char buf[96];
  std::snprintf(buf, sizeof(buf), "time jumped back by %.2f s", last_time_ - now);
  hold_reason_ = buf;
  if (active_ || queued()) hold_reason_ += ", plan " + std::to_string(active_ ? plan_id_ : queuedId()) + " abandoned";
  holdLastSetpoint();
  odom_stamp_ = std::min(odom_stamp_, now);
  joint_stamp_ = std::min(joint_stamp_, now);
  last_time_ = now;
}

Setpoint SetpointSampler::compute(double now) {
  Setpoint sp;
  std::string why;
  const bool fresh = stateFresh(now, &why);
  const bool pilot = fcu_known_ && !fcu_offboard_;  // the FCU is not taking our setpoints
  if (pilot) {
    if (active_ || queued())
      hold_reason_ = "FCU left OFFBOARD, plan " + std::to_string(active_ ? plan_id_ : queuedId()) + " abandoned";
    if (active_ || queued()) committed_plan_ = 0;
    active_ = false;
    queue_.clear();
    if (has_odom_) {  // follow the vehicle, so engaging OFFBOARD keeps it where it is
      hold_position_ = odom_position_;
      hold_yaw_ = odom_yaw_;
      has_hold_ = true;
    }
  }
  if (queued() && !fresh) {
    hold_reason_ = why + ", queued plan " + std::to_string(queuedId()) + " dropped";
    queue_.clear();
    committed_plan_ = 0;
  }
  while (queued() && now >= queue_.front().start) {  // the last one started wins
    activate(std::move(queue_.front().trajectory), queue_.front().id, queue_.front().start);
    queue_.pop_front();
  }
  if (active_ && !fresh) {
    // Freeze where the command was; the trajectory is abandoned (a replan must follow).
    holdAt(trajectory_.sample(config_.guard.robot, now - start_));
    active_ = false;
    committed_plan_ = 0;
    hold_reason_ = why + ", trajectory of plan " + std::to_string(plan_id_) + " abandoned";
  } else if (active_ && now - start_ > trajectory_.duration()) {
    holdAt(trajectory_.sample(config_.guard.robot, trajectory_.duration()));
    active_ = false;
    hold_reason_ = "trajectory of plan " + std::to_string(plan_id_) + " finished";
  }
  sp.plan_id = plan_id_;
  if (active_) {
    const double t = now - start_;
    const CoupledState s = trajectory_.sample(config_.guard.robot, t);
    sp.valid = true;
    sp.tracking = true;
    sp.position = s.position;
    sp.velocity = s.velocity;
    sp.acceleration = s.acceleration;
    sp.yaw = s.yaw;
    sp.yaw_rate = s.yaw_rate;
    sp.has_joints = true;
    sp.joints = clampJoints(s.joints);
    sp.joint_rates = s.joint_rates;
    // Stable text (no running time) so the status only changes with the situation.
    char buf[96];
    std::snprintf(buf, sizeof(buf), "tracking plan %u (T = %.2f s)", plan_id_, trajectory_.duration());
    sp.status = buf;
    if (queued()) sp.status += ", plan " + std::to_string(queuedId()) + " queued";
    return sp;
  }
  sp.valid = has_hold_;
  sp.follows_vehicle = pilot && has_odom_;
  sp.position = hold_position_;
  sp.yaw = hold_yaw_;
  sp.has_joints = has_hold_joints_;
  sp.joints = hold_joints_;
  sp.joint_rates = JointVector::Zero(hold_joints_.size());
  if (!fresh)  // with what it abandoned, when the stale input just did
    sp.status = "hold: " + (hold_reason_.rfind(why, 0) == 0 ? hold_reason_ : why);
  else if (pilot)
    sp.status = "hold: FCU not in OFFBOARD, following the odometry" +
                (hold_reason_.rfind("FCU left", 0) == 0 ? " (" + hold_reason_ + ")" : std::string());
  else if (queued())
    sp.status = "hold: waiting for plan " + std::to_string(queue_.front().id) + " to start";
  else
    sp.status = "hold: " + hold_reason_;
  return sp;
}

bool SetpointSampler::jointsAt(double t, JointPoint* point) const {
  if (active_) {
    const double tau = t - start_;
    point->position = clampJoints(trajectory_.joints.evaluate(tau, 0));
    point->velocity = trajectory_.joints.evaluate(tau, 1);
    return true;
  }
  if (!has_hold_joints_) return false;
  point->position = hold_joints_;
  point->velocity.setZero(hold_joints_.size());
  return true;
}

}  // namespace am_planning
