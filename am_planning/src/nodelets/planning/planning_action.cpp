// The action server planning/execute_ee_goal of the planning nodelet (see planning_action.h).
#include "am_planning/nodelets/planning/planning_action.h"

#include <am_mapping/ros/param_loader.h>
#include <tf2_eigen/tf2_eigen.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

namespace am_planning::ros_adapter {

using am_msgs::ExecuteEeGoalFeedback;
using am_msgs::ExecuteEeGoalResult;

ActionConfig loadActionConfig(const ros::NodeHandle& pnh, const std::string& owner) {
  am_mapping::ros_util::ParamLoader p(pnh, owner);
  ActionConfig c;
  p.required("action/feedback_rate", c.feedback_rate);
  p.required("action/settle_window", c.settle_window);
  p.required("action/settle_motion", c.settle_motion);
  p.required("action/settle_timeout", c.settle_timeout);
  p.required("action/position_tolerance", c.position_tolerance);
  p.required("action/direction_tolerance_deg", c.direction_tolerance_deg);
  p.required("action/stop_distance_factor", c.stop_distance_factor);
  p.required("action/stop_time_weight", c.stop_time_weight);
  p.required("action/stop_attempts", c.stop_attempts);
  if (c.stop_attempts < 1)
    p.reject(p.resolve("action/stop_attempts") + " must be >= 1 (got " + std::to_string(c.stop_attempts) + ")");
  p.positive("action/feedback_rate", c.feedback_rate);
  p.positive("action/settle_window", c.settle_window);
  p.positive("action/settle_motion", c.settle_motion);
  p.positive("action/settle_timeout", c.settle_timeout);
  p.positive("action/position_tolerance", c.position_tolerance);
  p.positive("action/direction_tolerance_deg", c.direction_tolerance_deg);
  p.positive("action/stop_time_weight", c.stop_time_weight);
  if (!(c.stop_distance_factor >= 1.0) || !std::isfinite(c.stop_distance_factor))
    p.reject(p.resolve("action/stop_distance_factor") + " must be >= 1 (got " + std::to_string(c.stop_distance_factor) +
             ")");
  p.finish();
  return c;
}

Eigen::Vector3d brakingOffset(const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                              const Eigen::Vector3d& a_max) {
  const double speed = velocity.norm();
  if (!(speed > 1e-9)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d dir = velocity / speed;
  double decel = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    if (std::abs(dir(i)) > 1e-12) decel = std::min(decel, a_max(i) / std::abs(dir(i)));
  const double speeding_up = std::max(0.0, acceleration.dot(dir));
  return dir * (speed * speed / (2.0 * decel) * (1.0 + speeding_up / decel));
}

Eigen::Vector3d brakingEePosition(const StartState& start, const RobotConfig& robot, const Eigen::Vector3d& a_max,
                                  double factor) {
  const Eigen::Vector3d body = start.position + factor * brakingOffset(start.velocity, start.acceleration, a_max);
  const Eigen::Matrix3d level = Eigen::AngleAxisd(start.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return body + level * armForwardKinematics(robot, start.joints).endEffector();
}

void measuredEndEffector(const MeasuredState& s, const RobotConfig& robot, Eigen::Vector3d* position,
                         Eigen::Vector3d* direction) {
  const ChainPoints arm = armForwardKinematics(robot, s.joints);
  const Eigen::Matrix3d R = s.orientation.normalized().toRotationMatrix();
  *position = s.position + R * arm.endEffector();
  *direction = (R * arm.approach).normalized();
}

double directionErrorDeg(const EeGoal& goal, const Eigen::Vector3d& direction) {
  constexpr double kDeg = 180.0 / M_PI;
  if (goal.mode == DirectionMode::kFixed) {
    const double c = direction.normalized().dot(goal.direction.normalized());
    return std::acos(std::max(-1.0, std::min(1.0, c))) * kDeg;
  }
  if (goal.mode == DirectionMode::kRange) {
    const Eigen::Vector3d below = goal.direction_min - direction, above = direction - goal.direction_max;
    const double excess = std::max(0.0, std::max(below.maxCoeff(), above.maxCoeff()));
    return std::asin(std::min(1.0, excess)) * kDeg;
  }
  return -1.0;
}

/// The goal the measured errors are taken against, in the planning frame.
struct ExecuteEeGoalServer::Target {
  EeGoal goal;
  Envelope envelope{Envelope::kPolyhedron};
};

namespace {

ExecuteEeGoalResult unmeasured(const am_msgs::PlanResult& plan) {
  ExecuteEeGoalResult r;
  r.plan = plan;
  r.position_error = -1.0;
  r.direction_error_deg = -1.0;
  r.measured_ee_direction.x = 1.0;
  return r;
}

std::string cm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * metres << " cm";
  return s.str();
}

}  // namespace

ExecuteEeGoalServer::ExecuteEeGoalServer(ros::NodeHandle& pnh, const PlanningConfig& config, const std::string& owner,
                                         Hooks hooks)
    : config_(loadActionConfig(pnh, owner)),
      planning_(config),
      owner_(owner),
      hooks_(std::move(hooks)),
      server_(pnh, "execute_ee_goal", [this](const am_msgs::ExecuteEeGoalGoalConstPtr& g) { execute(g); }, false) {
  setStopLimits(planning_.planner.limits);
  // Trajectories from the other interfaces (~ee_goal, ~ee_goal_full, ~plan_to_ee_pose) replace
  // an action's trajectory on the bridge: this tells when (plan ids only grow).
  trajectory_sub_ = pnh.subscribe<am_msgs::CoupledTrajectory>(
      "trajectory", 5, [this](const am_msgs::CoupledTrajectory::ConstPtr& t) {
        uint32_t seen = latest_plan_id_.load();
        while (t->plan_id > seen && !latest_plan_id_.compare_exchange_weak(seen, t->plan_id)) {
        }
        std::lock_guard<std::mutex> lock(latest_mutex_);
        if (!latest_ || t->plan_id > latest_->plan_id) latest_ = t;
      });
  server_.start();
}

void ExecuteEeGoalServer::setStopLimits(const DynamicLimits& limits) {
  PlannerConfig stop = planning_.planner;
  stop.limits = limits;
  stop.weights.time = config_.stop_time_weight;
  stop.envelope = Envelope::kPolyhedron;
  stop_planners_[0] = std::make_unique<CoupledPlanner>(planning_.robot, stop);
  stop.envelope = Envelope::kSphere;
  stop_planners_[1] = std::make_unique<CoupledPlanner>(planning_.robot, stop);
}

ExecuteEeGoalServer::~ExecuteEeGoalServer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  server_.shutdown();  // joins the execute thread, which sees stopping_
}

bool ExecuteEeGoalServer::sleepPeriod() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = std::chrono::duration<double>(1.0 / config_.feedback_rate);
  return !cv_.wait_for(lock, period, [this] { return stopping_; });
}

bool ExecuteEeGoalServer::wait(std::future<PlanReply>& f, PlanReply* reply) {
  while (f.wait_for(std::chrono::duration<double>(1.0 / config_.feedback_rate)) != std::future_status::ready) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return false;
  }
  *reply = f.get();
  return true;
}

bool ExecuteEeGoalServer::distance(const Target& target, double* metres, Eigen::Vector3d* position,
                                   Eigen::Vector3d* direction) const {
  const MeasuredState s = hooks_.measured_state();
  const ros::Time now = ros::Time::now();
  if (!s.has_odom || !s.has_joints || (now - s.odom_stamp).toSec() > planning_.state_timeout ||
      (now - s.joints_stamp).toSec() > planning_.state_timeout)
    return false;
  measuredEndEffector(s, planning_.robot, position, direction);
  *metres = (*position - target.goal.position).norm();
  return true;
}

bool ExecuteEeGoalServer::measure(const Target& target, ExecuteEeGoalResult* result) const {
  Eigen::Vector3d p, d;
  if (!distance(target, &result->position_error, &p, &d)) return false;
  result->direction_error_deg = directionErrorDeg(target.goal, d);
  result->measured_ee_position = tf2::toMsg(p);
  tf2::toMsg(d, result->measured_ee_direction);
  return true;
}

namespace {

ros::Time arrivalOf(const am_msgs::CoupledTrajectory& trajectory) {
  double duration = 0.0;
  for (double d : trajectory.durations) duration += d;
  return trajectory.header.stamp + ros::Duration(duration);
}

}  // namespace

ExecuteEeGoalServer::Watch ExecuteEeGoalServer::watch(const am_msgs::CoupledTrajectory& trajectory,
                                                      const Target& target, uint8_t phase) {
  uint32_t watched = trajectory.plan_id;
  ros::Time arrival = arrivalOf(trajectory);
  ros::Time give_up = arrival + ros::Duration(config_.settle_timeout);
  std::deque<std::pair<ros::Time, Eigen::Vector3d>> window;  // end-effector over the last settle_window
  while (sleepPeriod()) {
    // While stopping, the cancel that started it is still pending: only a new goal ends it.
    if (server_.isNewGoalAvailable()) return Watch::kPreemptedByGoal;
    if (phase != ExecuteEeGoalFeedback::STOPPING && server_.isPreemptRequested()) return Watch::kCancelled;
    if (latest_plan_id_.load() > watched) {
      am_msgs::CoupledTrajectory::ConstPtr latest;
      {
        std::lock_guard<std::mutex> lock(latest_mutex_);
        latest = latest_;
      }
      // A replan of the same goal (map guard, receding horizon) belongs to it: watch that one.
      if (!latest || trajectory.goal_id == 0 || latest->goal_id != trajectory.goal_id) return Watch::kReplaced;
      watched = latest->plan_id;
      arrival = arrivalOf(*latest);
      give_up = arrival + ros::Duration(config_.settle_timeout);
      window.clear();
    }
    ExecuteEeGoalFeedback fb;
    Eigen::Vector3d p, d;
    if (!distance(target, &fb.ee_distance, &p, &d)) return Watch::kStaleState;
    const ros::Time now = ros::Time::now();
    fb.phase = phase;
    fb.time_to_arrival = std::max(0.0, (arrival - now).toSec());
    if (now >= arrival) {
      if (phase != ExecuteEeGoalFeedback::STOPPING) fb.phase = ExecuteEeGoalFeedback::SETTLING;
      // The window keeps the newest sample at least settle_window old, and all after it.
      window.emplace_back(now, p);
      while (window.size() >= 2 && (now - window[1].first).toSec() >= config_.settle_window) window.pop_front();
      double motion = 0.0;
      for (const auto& w : window) motion = std::max(motion, (w.second - p).norm());
      const bool spans = (now - window.front().first).toSec() >= config_.settle_window;
      if (spans && motion <= config_.settle_motion) return Watch::kSettled;
      if (now >= give_up) return Watch::kSettleTimeout;
    }
    server_.publishFeedback(fb);
  }
  return Watch::kShutdown;
}

void ExecuteEeGoalServer::execute(const am_msgs::ExecuteEeGoalGoalConstPtr& goal) {
  Target target;
  {
    GoalRequest request;
    std::string why;
    if (goalFromMsg(goal->goal, &request, &why)) {
      target.goal = request.goal;
      target.envelope = request.envelope;
    }  // else: the worker refuses it below, with the same reason
  }
  ExecuteEeGoalFeedback fb;
  fb.phase = ExecuteEeGoalFeedback::PLANNING;
  Eigen::Vector3d p, d;
  distance(target, &fb.ee_distance, &p, &d);  // 0 without a fresh state (the worker refuses then)
  server_.publishFeedback(fb);
  std::future<PlanReply> pending = hooks_.submit(goal->goal, goal->execute, GoalFromStart());
  PlanReply reply;
  if (!wait(pending, &reply)) return server_.setAborted(unmeasured(reply.result), "the planner is shutting down");
  ExecuteEeGoalResult result = unmeasured(reply.result);
  if (reply.result.status != am_msgs::PlanResult::SUCCESS) {
    ROS_WARN_STREAM(owner_ << ": execute_ee_goal: goal " << reply.result.goal_id
                           << " aborted: " << reply.result.reason);
    return server_.setAborted(result, reply.result.reason);
  }
  if (!goal->execute) return server_.setSucceeded(result, "planned (not executed)");
  // Goals in another frame were transformed by the worker: measure against the planned final
  // end-effector pose then (the audit holds it to the goal within 0.1 mm and 0.05 deg).
  const std::string& frame = goal->goal.header.frame_id;
  if (!frame.empty() && frame != planning_.frame_id) {
    tf2::fromMsg(reply.result.ee_final_position, target.goal.position);
    if (target.goal.mode == DirectionMode::kFixed) tf2::fromMsg(reply.result.ee_final_direction, target.goal.direction);
  }
  const Watch flown = watch(reply.trajectory, target, ExecuteEeGoalFeedback::FLYING);
  switch (flown) {
    case Watch::kSettled:
    case Watch::kSettleTimeout:
      break;
    case Watch::kPreemptedByGoal:
      return server_.setPreempted(result, "preempted by a new goal (planned from the reference state)");
    case Watch::kCancelled:
      return cancel(target, &result);
    case Watch::kReplaced:
      return server_.setAborted(result,
                                "replaced by a trajectory from ~ee_goal, ~ee_goal_full or ~plan_to_ee_pose (plan " +
                                    std::to_string(latest_plan_id_.load()) + ")");
    case Watch::kStaleState:
      return server_.setAborted(result, "no fresh odometry / joint states (state_timeout " +
                                            std::to_string(planning_.state_timeout) +
                                            " s): cannot measure the end-effector");
    case Watch::kShutdown:
      return server_.setAborted(result, "the planner is shutting down");
  }
  if (!measure(target, &result))
    return server_.setAborted(result, "no fresh odometry / joint states: cannot measure the end-effector");
  std::string miss;
  if (result.position_error > config_.position_tolerance)
    miss = "end-effector " + cm(result.position_error) + " from the goal (position_tolerance " +
           cm(config_.position_tolerance) + ")";
  if (result.direction_error_deg > config_.direction_tolerance_deg)
    miss += (miss.empty() ? "" : ", ") + std::string("approach direction ") +
            std::to_string(result.direction_error_deg) +
            " deg off (direction_tolerance_deg " + std::to_string(config_.direction_tolerance_deg) + ")";
  std::ostringstream text;
  text << "reached: end-effector error " << cm(result.position_error);
  if (result.direction_error_deg >= 0.0) text << ", direction error " << result.direction_error_deg << " deg";
  const std::string settled =
      flown == Watch::kSettled ? "settled" : "not settled by settle_timeout after the arrival time";
  if (!miss.empty()) return server_.setAborted(result, settled + ", but " + miss);
  if (flown == Watch::kSettleTimeout) text << " (" << settled << ")";
  server_.setSucceeded(result, text.str());
}

// Cancel = a smooth stop within the limits, then hold. There is no braking mode in the bridge:
// instead the existing coupled planner plans from the reference state (a moving start, the same
// in-flight replan path as every goal) to the end-effector position at the current motion's
// braking point (|v|^2 / (2 a_max) ahead along the reference velocity, times
// stop_distance_factor; body at rest there, arm as it is, no direction). That trajectory is
// collision-checked and audited against the limits like any other, and the bridge flies it and
// then holds its end state. If that plan fails, nothing new is published (the bridge finishes
// the current trajectory and holds, as always) and the result says so.
// Two choices make it a stop rather than a slow detour (measured with am_plan from 0.43 and
// 0.8 m/s, S1's map): with planning.yaml's time weight (1) the planner takes 4.9 s and swings
// 0.24 m past the end point and back; with stop_time_weight 1000 it brakes at a_max. At exactly
// the bang-bang distance a smooth deceleration must still overshoot and return (0.8 m/s: 1.84 s
// above 0.05 m/s); 1.5 times that distance stops without overshoot in 0.50 s from 0.43 m/s and
// 1.01 s from 0.8 m/s (v / a_max: 0.43 and 0.8 s). A start that still accelerates along v
// needs more room (0.43 m/s, +0.9 m/s^2: T = 3.0 s with 1.5x, 0.93 s with the (1 + a_v / A)
// term). SLSQP still fails on some stop problems (0.8 m/s, -0.5 m/s^2, 1.5x) that a longer
// one solves (3x): up to stop_attempts plans, each from the then current reference.
void ExecuteEeGoalServer::cancel(const Target& target, ExecuteEeGoalResult* result) {
  ExecuteEeGoalFeedback fb;
  fb.phase = ExecuteEeGoalFeedback::STOPPING;
  server_.publishFeedback(fb);
  am_msgs::EeGoal stop;
  stop.header.frame_id = planning_.frame_id;
  stop.direction_mode = am_msgs::EeGoal::DIRECTION_NONE;
  stop.envelope = static_cast<uint8_t>(target.envelope);
  struct StopInfo {
    bool at_rest{false};
    Eigen::Vector3d ee{Eigen::Vector3d::Zero()};
    double speed{0.0};
  };
  const RobotConfig robot = planning_.robot;
  const Eigen::Vector3d a_max = planning_.planner.limits.a_max;
  const CoupledPlanner* planner = stop_planners_[target.envelope == Envelope::kSphere ? 1 : 0].get();
  std::shared_ptr<StopInfo> info;
  PlanReply reply;
  int tried = 0;
  while (tried < config_.stop_attempts) {
    info = std::make_shared<StopInfo>();  // written by the worker before it answers
    const double factor = ++tried * config_.stop_distance_factor;
    GoalFromStart to_braking_point = [info, robot, a_max, factor, planner](
                                         const StartChoice& start, GoalRequest* request,
                                         std::string* why) -> const CoupledPlanner* {
      if (!start.from_reference) {
        info->at_rest = true;
        *why = start.note.empty() ? "no active trajectory" : start.note;
        return nullptr;
      }
      if (!start.in_motion) {
        info->at_rest = true;
        *why = "the trajectory has ended";
        return nullptr;
      }
      info->speed = start.start.velocity.norm();
      info->ee = brakingEePosition(start.start, robot, a_max, factor);
      request->goal.position = info->ee;
      request->goal.mode = DirectionMode::kNone;
      return planner;
    };
    std::future<PlanReply> pending = hooks_.submit(stop, true, to_braking_point);
    if (!wait(pending, &reply)) return server_.setAborted(*result, "cancelled; the planner is shutting down");
    if (info->at_rest || reply.result.status == am_msgs::PlanResult::SUCCESS || server_.isNewGoalAvailable()) break;
    ROS_WARN_STREAM(owner_ << ": execute_ee_goal: stop plan " << tried << " of " << config_.stop_attempts
                           << " (distance factor " << factor << ") failed: " << reply.result.reason);
  }
  result->plan = reply.result;
  if (info->at_rest) {
    measure(target, result);
    return server_.setPreempted(*result, "cancelled: nothing to stop (" + reply.result.reason + "): holding");
  }
  if (reply.result.status != am_msgs::PlanResult::SUCCESS) {
    ROS_WARN_STREAM(owner_ << ": execute_ee_goal: cancelled, no stop plan: " << reply.result.reason);
    return server_.setPreempted(*result, "cancelled, but no stop plan in " + std::to_string(tried) +
                                             " attempt(s) (last: " + reply.result.reason +
                                             "): nothing new was sent, the robot finishes the current trajectory "
                                             "and holds at its end");
  }
  ROS_INFO_STREAM(owner_ << ": execute_ee_goal: cancelled at " << info->speed << " m/s: stopping in "
                         << reply.result.stats.arrival_time_s << " s");
  const Watch w = watch(reply.trajectory, target, ExecuteEeGoalFeedback::STOPPING);
  measure(target, result);
  std::ostringstream text;
  text << "cancelled: stop planned at " << info->speed << " m/s (" << reply.result.stats.arrival_time_s
       << " s, attempt " << tried << ")";
  if (w == Watch::kSettled) text << ", stopped and holding";
  if (w == Watch::kSettleTimeout) text << ", holding (not settled by settle_timeout after the stop)";
  server_.setPreempted(*result, text.str());
}

}  // namespace am_planning::ros_adapter
