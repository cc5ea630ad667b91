// The planning nodelet's receding-horizon flight with a sensor (issue 18): one goal at a
// time, replanned every online/replan_period and at once when a map change meets its plan;
// only committed trajectories (their whole swept hull, with a stopping tail, in observed free
// space) reach the bridge, each also on ~committed with the map revision it was checked on.
// The goal ends once: SUCCESS when the whole plan to the goal is committed (the action then
// watches that trajectory as usual), GOAL_OCCUPIED, NO_PROGRESS, SENSOR_TIMEOUT or SUPERSEDED.
// Runs on the nodelet's worker thread only. ROS side (core: online/receding_horizon.h).
#pragma once

#include <am_msgs/CommittedTrajectory.h>
#include <am_msgs/PlanResult.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <functional>
#include <future>
#include <memory>
#include <string>

#include "am_mapping/shared_map.h"
#include "am_planning/nodelets/planning/planning_action.h"
#include "am_planning/nodelets/planning/planning_config.h"
#include "am_planning/nodelets/planning/planning_messages.h"
#include "am_planning/online/receding_horizon.h"
#include "am_planning/ros/trajectory_conversions.h"

namespace am_planning::ros_adapter {

class OnlineFlight {
 public:
  struct Hooks {
    /// The start of a plan beginning at t0 (the nodelet's chooseStart over what the bridge flies).
    std::function<StartChoice(const ros::Time& t0)> start_at;
    /// Sends a trajectory to the bridge from `stamp` for goal `goal_id`; returns its plan id.
    std::function<uint32_t(const CoupledTrajectory&, const ros::Time& stamp, uint32_t goal_id, const GoalRequest&)>
        send;
    std::function<void(const am_msgs::PlanResult&)> publish_result;
    std::function<void(const am_mapping::CorridorResult&, const ros::Time&)> publish_corridor;
    /// The measured state is fresh: "" or what is wrong with it.
    std::function<std::string(const ros::Time& now)> state_problem;
  };

  OnlineFlight(ros::NodeHandle& pnh, const PlanningConfig& config, std::shared_ptr<am_mapping::SharedMap> map,
               const CoupledPlanner* planners[2], Hooks hooks);

  bool active() const { return horizon_.active(); }
  /// A new goal (already in the planning frame): supersedes the active one, plans at once.
  void start(uint32_t goal_id, const GoalRequest& request, std::shared_ptr<std::promise<PlanReply>> reply);
  /// Ends the active goal as SUPERSEDED (a cancel, a goal through another interface).
  void supersede(const std::string& why);
  /// The periodic replan and the checks (stall, sensor, stop events); call when due.
  void tick();
  /// The map changed: the tick when it is due (a map changing at the sensor's rate must not
  /// starve it), else the stall check and a replan at once when the change meets the plan in
  /// front of the robot.
  void mapChanged();
  /// Wall seconds until tick() is due (0: now); a large value when no goal is active.
  double secondsToTick() const;
  /// The mapping's sensor status (am_msgs/SensorStatus: status, reason), stored for tick().
  void sensorStatus(uint8_t status, const std::string& reason);

  /// Receding-horizon settings for the next goal (live tuning); the goal flown keeps its own.
  void setHorizonConfig(const RecedingHorizonConfig& c) { next_horizon_ = c; }

 private:
  void replan(const std::string& why);
  /// Ends the goal NO_PROGRESS when RecedingHorizon::check() says so at `now`; true then.
  bool endIfStalled(const ros::Time& now);
  bool deliver(OnlineStep& step, const StartChoice& start, const ros::Time& t0);
  void publishCommitted(const OnlineStep& step, uint32_t plan_id, const ros::Time& stamp);
  void end(uint8_t status, const std::string& reason, const OnlineStep* last);
  void reportStopOnce();
  /// The message info of this goal's trajectory `plan_id` flown from `start`.
  ros_conv::TrajectoryMsgInfo msgInfo(uint32_t plan_id, const ros::Time& start) const;

  PlanningConfig config_;
  std::shared_ptr<am_mapping::SharedMap> map_;
  const CoupledPlanner* planners_[2];
  Hooks hooks_;
  RecedingHorizon horizon_;
  RecedingHorizonConfig next_horizon_;  ///< applied at the next start()
  ros::Publisher committed_pub_, markers_pub_;
  GoalRequest request_;
  std::shared_ptr<std::promise<PlanReply>> reply_;
  ros::Time next_tick_;
  CoupledTrajectory optimistic_;  ///< the last plan (from optimistic_start_), for map-change checks
  ros::Time optimistic_start_;
  uint32_t committed_plan_id_{0};
  uint32_t stop_reported_plan_id_{0};
  uint8_t sensor_status_{0};
  std::string sensor_reason_;
  bool sensor_timed_out_{false};
};

}  // namespace am_planning::ros_adapter
