// The receding-horizon flight of the planning nodelet (see planning_online.h).
#include "am_planning/nodelets/planning/planning_online.h"

#include <am_msgs/SensorStatus.h>

#include <algorithm>
#include <sstream>

#include "am_planning/nodelets/planning/planning_visualization.h"
#include "am_planning/ros/trajectory_conversions.h"
#include "am_planning/safety/map_guard.h"

namespace am_planning::ros_adapter {

OnlineFlight::OnlineFlight(ros::NodeHandle& pnh, const PlanningConfig& config,
                           std::shared_ptr<am_mapping::SharedMap> map, const CoupledPlanner* planners[2], Hooks hooks)
    : config_(config),
      map_(std::move(map)),
      planners_{planners[0], planners[1]},
      hooks_(std::move(hooks)),
      horizon_(config.robot, config.online.horizon),
      next_horizon_(config.online.horizon) {
  committed_pub_ = pnh.advertise<am_msgs::CommittedTrajectory>("committed", 20, true);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
}

double OnlineFlight::secondsToTick() const {
  if (!horizon_.active()) return 3600.0;
  return std::max(0.0, (next_tick_ - ros::Time::now()).toSec());
}

void OnlineFlight::sensorStatus(uint8_t status, const std::string& reason) {
  sensor_status_ = status;
  sensor_reason_ = reason;
}

void OnlineFlight::start(uint32_t goal_id, const GoalRequest& request, std::shared_ptr<std::promise<PlanReply>> reply) {
  if (horizon_.active()) supersede("superseded by goal " + std::to_string(goal_id));
  const ros::Time now = ros::Time::now();
  request_ = request;
  reply_ = std::move(reply);
  stop_reported_plan_id_ = 0;
  sensor_timed_out_ = false;
  optimistic_ = CoupledTrajectory();
  config_.online.horizon = next_horizon_;
  horizon_ = RecedingHorizon(config_.robot, next_horizon_);
  horizon_.start(goal_id, request.goal, now.toSec());
  const std::string problem = hooks_.state_problem(now);
  if (!problem.empty()) return end(am_msgs::PlanResult::NO_STATE, problem, nullptr);
  replan("new goal");
}

void OnlineFlight::supersede(const std::string& why) {
  if (horizon_.active()) end(am_msgs::PlanResult::SUPERSEDED, why, nullptr);
}

void OnlineFlight::tick() {
  if (!horizon_.active()) return;
  const ros::Time now = ros::Time::now();
  if (sensor_status_ == am_msgs::SensorStatus::TIMEOUT) {
    // No new map: finish the committed part (the bridge flies it to rest), never beyond it.
    const double left = horizon_.committedStart() + horizon_.committed().duration() - now.toSec();
    std::ostringstream why;
    why << "the sensor stopped (" << sensor_reason_ << "): finishing the committed trajectory, at rest in "
        << std::max(0.0, left) << " s";
    return end(am_msgs::PlanResult::SENSOR_TIMEOUT, why.str(), nullptr);
  }
  if (endIfStalled(now)) return;
  reportStopOnce();
  replan("periodic");
}

bool OnlineFlight::endIfStalled(const ros::Time& now) {
  std::string why;
  if (horizon_.check(now.toSec(), &why) != OnlineOutcome::kNoProgress) return false;
  end(am_msgs::PlanResult::NO_PROGRESS, why, nullptr);
  return true;
}

void OnlineFlight::mapChanged() {
  if (!horizon_.active()) return;
  // The map changes at the sensor's rate, and every change wakes the worker before its tick's
  // timeout: run the tick (stall check, periodic replan) here when it is due, and check for a
  // stall on every change, so that a busy map never starves them (a robot stuck while its
  // replans keep meeting new cells would otherwise never end its goal).
  if (secondsToTick() <= 0.0) return tick();
  if (endIfStalled(ros::Time::now()) || optimistic_.empty()) return;
  const double t = (ros::Time::now() - optimistic_start_).toSec();
  if (t >= optimistic_.duration()) return;
  MapCollision hit;
  {
    const am_mapping::SharedMap::ReadHandle map = map_->read();
    if (!map) return;
    hit = firstMapCollision(config_.robot, optimistic_, std::max(0.0, t), optimistic_.duration(), *map);
  }
  if (hit.collides) replan("the map changed in front of the robot");
}

void OnlineFlight::replan(const std::string& why) {
  const ros::Time begin = ros::Time::now();
  next_tick_ = begin + ros::Duration(config_.online.horizon.replan_period_s);
  const double lead = std::max(config_.online.horizon.lead_time_s, horizon_.leadTime());
  const ros::Time t0 = begin + ros::Duration(lead);
  const StartChoice start = hooks_.start_at(t0);
  const CoupledPlanner& planner = *planners_[request_.envelope == Envelope::kSphere ? 1 : 0];
  OnlineStep step;
  {
    const am_mapping::SharedMap::ReadHandle map = map_->read();
    if (!map) return;
    try {
      step = horizon_.replan(planner, start.start, t0.toSec(), *map);
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("online: the replan threw: " << e.what() << ": keeping the committed trajectory");
      return;
    }
  }
  if (!step.planned) return;  // a move to look is flown: nothing replaces it
  horizon_.recordLatency((ros::Time::now() - begin).toSec());
  hooks_.publish_corridor(step.plan.corridor, ros::Time::now());
  if (step.outcome == OnlineOutcome::kGoalOccupied)
    return end(am_msgs::PlanResult::GOAL_OCCUPIED, "in the map seen so far: " + step.plan.reason, &step);
  if (!step.commit) {
    ROS_WARN_STREAM_THROTTLE(2.0, "online: goal " << horizon_.goalId() << " (" << why << "): " << step.reason
                                                  << ": keeping the committed trajectory");
    return;
  }
  if (!deliver(step, start, t0)) return;
  if (step.outcome == OnlineOutcome::kCommittedToGoal) {
    std::ostringstream text;
    text << "committed to the goal after " << horizon_.replans() << " replans (" << step.plan.stats.total_time_ms
         << " ms this one)";
    end(am_msgs::PlanResult::SUCCESS, text.str(), &step);
  }
}

bool OnlineFlight::deliver(OnlineStep& step, const StartChoice& start, const ros::Time& t0) {
  const ros::Time done = ros::Time::now();
  ros::Time stamp = t0;
  if (start.in_motion && done > t0 + ros::Duration(config_.late_tolerance)) {
    ROS_WARN_STREAM("online: goal " << horizon_.goalId() << ": the replan took " << (done - t0).toSec()
                                    << " s past its start: keeping the committed trajectory");
    return false;
  }
  if (!start.in_motion && stamp < done + ros::Duration(0.05)) stamp = done + ros::Duration(0.05);
  step.t0 = stamp.toSec();
  const uint32_t plan_id = hooks_.send(step.commitment.trajectory, stamp, horizon_.goalId(), request_);
  horizon_.accept(step);
  committed_plan_id_ = plan_id;
  optimistic_ = step.plan.trajectory;
  optimistic_start_ = stamp;
  publishCommitted(step, plan_id, stamp);
  return true;
}

void OnlineFlight::publishCommitted(const OnlineStep& step, uint32_t plan_id, const ros::Time& stamp) {
  ros_conv::TrajectoryMsgInfo info = msgInfo(plan_id, stamp);
  am_msgs::CommittedTrajectory msg;
  msg.header.frame_id = config_.frame_id;
  msg.header.stamp = stamp;
  msg.goal_id = horizon_.goalId();
  msg.map_revision = step.map_revision;
  const Commitment& c = step.commitment;
  msg.commit_time = c.t_commit;
  msg.tail_duration = c.tail_s;
  msg.reaches_goal = c.whole_plan;
  msg.first_unknown_time = c.t_first_contact;
  msg.solve_time = step.plan.stats.total_time_ms / 1000.0;
  msg.trajectory = ros_conv::toMsg(c.trajectory, info);
  CoupledTrajectory rest;
  if (!c.whole_plan && c.t_commit < step.plan.trajectory.duration()) {
    rest = step.plan.trajectory.tailFrom(c.t_commit);
    info.start = stamp + ros::Duration(c.t_commit);
    msg.optimistic = ros_conv::toMsg(rest, info);
  }
  committed_pub_.publish(msg);
  visualization_msgs::MarkerArray markers =
      planMarkers(c.trajectory, config_.robot, request_.goal, config_.viz, config_.frame_id, stamp);
  if (!rest.empty()) {
    const visualization_msgs::MarkerArray more = optimisticMarkers(rest, config_.robot, config_.viz, config_.frame_id, stamp);
    markers.markers.insert(markers.markers.end(), more.markers.begin(), more.markers.end());
  }
  markers_pub_.publish(markers);
}

ros_conv::TrajectoryMsgInfo OnlineFlight::msgInfo(uint32_t plan_id, const ros::Time& start) const {
  ros_conv::TrajectoryMsgInfo info;
  info.frame_id = config_.frame_id;
  info.start = start;
  info.joint_names = config_.joint_names;
  info.plan_id = plan_id;
  info.goal_id = horizon_.goalId();
  return info;
}

void OnlineFlight::reportStopOnce() {
  if (committed_plan_id_ == 0 || stop_reported_plan_id_ == committed_plan_id_) return;
  const double end_time = horizon_.committedStart() + horizon_.committed().duration();
  if (ros::Time::now().toSec() < end_time) return;
  stop_reported_plan_id_ = committed_plan_id_;
  std::ostringstream why;
  why << "goal " << horizon_.goalId() << ": at rest at the end of committed plan " << committed_plan_id_
      << ", waiting for the map to show a way on (stall_timeout " << config_.online.horizon.stall_timeout_s << " s)";
  ROS_WARN_STREAM("online: " << why.str());
  hooks_.publish_result(failureResult(horizon_.goalId(), am_msgs::PlanResult::STOPPED, why.str(), config_.frame_id,
                                      ros::Time::now()));
}

void OnlineFlight::end(uint8_t status, const std::string& reason, const OnlineStep* last) {
  const ros::Time now = ros::Time::now();
  PlanReply reply;
  if (last && last->plan.ok()) {
    reply.result = resultToMsg(horizon_.goalId(), last->plan, config_.robot, config_.frame_id, now);
  } else {
    reply.result = failureResult(horizon_.goalId(), status, reason, config_.frame_id, now);
  }
  reply.result.status = status;
  reply.result.reason = reason;
  if (status == am_msgs::PlanResult::SUCCESS && last) {
    reply.trajectory = ros_conv::toMsg(last->commitment.trajectory, msgInfo(committed_plan_id_, optimistic_start_));
  }
  if (status == am_msgs::PlanResult::SUCCESS)
    ROS_INFO_STREAM("online: goal " << horizon_.goalId() << ": " << reason);
  else
    ROS_WARN_STREAM("online: goal " << horizon_.goalId() << " ended: " << reason);
  horizon_.finish();
  optimistic_ = CoupledTrajectory();
  hooks_.publish_result(reply.result);
  if (reply_) reply_->set_value(std::move(reply));
  reply_.reset();
}

}  // namespace am_planning::ros_adapter
