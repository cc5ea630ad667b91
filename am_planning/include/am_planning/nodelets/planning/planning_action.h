// The planning nodelet's action server planning/execute_ee_goal (am_msgs/ExecuteEeGoal): the
// interface lab scripts drive like move_base. ROS side only.
//
// It owns no planner: goals go through the nodelet's goal queue and worker (Hooks::submit), so
// a goal that arrives in flight is planned from the active trajectory's reference state, like
// every other goal; the measured state is the nodelet's own (odometry + joint states).
//  - success: the trajectory is flown, then the robot settles; the result carries the measured
//    final end-effector error (forward kinematics of the measured state); SUCCEEDED when it is
//    within the tolerances (action/ parameters), else ABORTED with the numbers.
//  - a plan that fails: ABORTED with the planner's status and reason.
//  - a new goal preempts the active one (PREEMPTED): the new one replans from the reference.
//  - cancel: a stop plan (see ExecuteEeGoalServer::cancel in planning_action.cpp), then
//    PREEMPTED once the robot is at rest.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <am_msgs/CoupledTrajectory.h>
#include <am_msgs/EeGoal.h>
#include <am_msgs/ExecuteEeGoalAction.h>
#include <am_msgs/PlanResult.h>
#include <ros/node_handle.h>
#include <ros/subscriber.h>

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>

#include "am_planning/model/robot_model.h"
#include "am_planning/nodelets/planning/planning_config.h"
#include "am_planning/nodelets/planning/planning_messages.h"
#include "am_planning/planner/planner.h"

namespace am_planning::ros_adapter {

/// What the worker answers for one goal (the trajectory is empty unless a plan was found).
struct PlanReply {
  am_msgs::PlanResult result;
  am_msgs::CoupledTrajectory trajectory;
};

/// Sets a job's goal once its start state is known (called by the worker after it chose the
/// start) and returns the planner to plan it with; nullptr with the reason refuses the job
/// (nothing is planned or published).
using GoalFromStart =
    std::function<const CoupledPlanner*(const StartChoice& start, GoalRequest* request, std::string* why)>;

/// Parameters of the action server (planning.yaml `action/`; all required).
struct ActionConfig {
  double feedback_rate{10.0};           ///< Hz, feedback and condition checks
  double settle_window{0.5};            ///< s; settled = the end-effector moved less than settle_motion over this long
  double settle_motion{0.005};          ///< m
  double settle_timeout{5.0};           ///< s after the arrival time; then the error is measured as it is
  double position_tolerance{0.05};      ///< m, measured final end-effector error for SUCCEEDED
  double direction_tolerance_deg{5.0};  ///< deg, measured final approach direction error for SUCCEEDED
  /// Cancel: the stop's end point is this many times the braking distance at a_max ahead (>= 1;
  /// a smooth deceleration cannot stop in the bang-bang distance without overshooting).
  double stop_distance_factor{1.5};
  /// Cancel: the stop plan's cost weight on T (l4 of eq. 20a), large so that the stop is near the
  /// fastest the limits allow (the other weights are planning.yaml's).
  double stop_time_weight{1000.0};
  /// Cancel: stop plans tried, each from the then current reference, attempt i (from 0) with
  /// (i + 1) x stop_distance_factor (SLSQP fails on some stop problems that a longer one solves).
  int stop_attempts{3};
};

/// Reads `action/...` of the private node handle; throws std::invalid_argument naming each bad key.
ActionConfig loadActionConfig(const ros::NodeHandle& pnh, const std::string& owner);

/// Where braking at the largest deceleration A the per-axis limits allow along the velocity
/// takes the body: |v|^2 / (2 A) along v, A = min_i a_max_i / |v_i / |v|| (m, world), longer
/// by the factor (1 + a_v / A) while the body still accelerates along v (a_v = acceleration
/// along v, > 0), which has to be taken out first.
Eigen::Vector3d brakingOffset(const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                              const Eigen::Vector3d& a_max);

/// The end-effector position with the body at rest (level, same yaw) `factor` braking offsets
/// ahead of `start` and the arm at `start`'s joint angles.
Eigen::Vector3d brakingEePosition(const StartState& start, const RobotConfig& robot, const Eigen::Vector3d& a_max,
                                  double factor);

/// End-effector position and approach direction (world) of a measured state.
void measuredEndEffector(const MeasuredState& s, const RobotConfig& robot, Eigen::Vector3d* position,
                         Eigen::Vector3d* direction);

/// Direction error (deg) of `direction` against the goal: the angle (fixed), asin of the
/// largest component outside the range (range, 0 inside), -1 for a position-only goal.
double directionErrorDeg(const EeGoal& goal, const Eigen::Vector3d& direction);

class ExecuteEeGoalServer {
 public:
  struct Hooks {
    /// Validates and queues a goal on the nodelet's worker (its ~result is published as for
    /// every goal); the future is always fulfilled (also on refusal and shutdown).
    std::function<std::future<PlanReply>(const am_msgs::EeGoal& goal, bool execute, GoalFromStart goal_from_start)>
        submit;
    /// The nodelet's latest measured state.
    std::function<MeasuredState()> measured_state;
  };

  /// Serves `<pnh>/execute_ee_goal`; reads `action/...` (throws on bad parameters).
  ExecuteEeGoalServer(ros::NodeHandle& pnh, const PlanningConfig& config, const std::string& owner, Hooks hooks);
  /// Ends a running goal (ABORTED, "shutting down") and joins the server's thread.
  ~ExecuteEeGoalServer();

  /// The limits of the stop plans (a cancel's): the planner's tuned limits within the bridge's
  /// live envelope. Worker thread only, between plans (the stop plans run there).
  void setStopLimits(const DynamicLimits& limits);

  ExecuteEeGoalServer(const ExecuteEeGoalServer&) = delete;
  ExecuteEeGoalServer& operator=(const ExecuteEeGoalServer&) = delete;

 private:
  using Server = actionlib::SimpleActionServer<am_msgs::ExecuteEeGoalAction>;
  enum class Watch { kSettled, kSettleTimeout, kPreemptedByGoal, kCancelled, kReplaced, kStaleState, kShutdown };
  struct Target;

  void execute(const am_msgs::ExecuteEeGoalGoalConstPtr& goal);
  /// Waits for the worker's answer (false on shutdown).
  bool wait(std::future<PlanReply>& f, PlanReply* reply);
  /// Flies the trajectory of `reply` until it has ended and the robot settled (or the settle
  /// timeout), publishing feedback in `phase`; stops early on preempt/cancel/replacement.
  Watch watch(const am_msgs::CoupledTrajectory& trajectory, const Target& target, uint8_t phase);
  void cancel(const Target& target, am_msgs::ExecuteEeGoalResult* result);
  /// Fills the measured end-effector fields of `result`; false when the state is stale.
  bool measure(const Target& target, am_msgs::ExecuteEeGoalResult* result) const;
  /// Measured end-effector distance to the target (m); false when the state is stale.
  bool distance(const Target& target, double* metres, Eigen::Vector3d* position, Eigen::Vector3d* direction) const;
  bool sleepPeriod();

  ActionConfig config_;
  PlanningConfig planning_;
  std::unique_ptr<CoupledPlanner> stop_planners_[2];  ///< polyhedron, sphere; stop_time_weight
  std::string owner_;
  Hooks hooks_;
  std::atomic<uint32_t> latest_plan_id_{0};  ///< of the last trajectory on ~trajectory
  std::mutex mutex_;
  std::mutex latest_mutex_;
  am_msgs::CoupledTrajectory::ConstPtr latest_;  ///< the newest on ~trajectory (under latest_mutex_)
  std::condition_variable cv_;
  bool stopping_{false};
  ros::Subscriber trajectory_sub_;
  Server server_;  ///< last: its thread runs execute() on the members above
};

}  // namespace am_planning::ros_adapter
