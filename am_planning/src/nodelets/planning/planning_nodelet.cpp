// Planning nodelet: thin ROS adapter around am_planning::CoupledPlanner.
//
// Inputs  ~ee_goal (geometry_msgs/PoseStamped; approach direction = the pose's x axis, or
//         position only with ee_goal_direction: none), ~ee_goal_full (am_msgs/EeGoal),
//         service ~plan_to_ee_pose (am_msgs/PlanToEePose), action ~execute_ee_goal
//         (am_msgs/ExecuteEeGoal, planning_action.cpp), odometry + joint states (params).
// Outputs ~result (am_msgs/PlanResult, exactly one per goal), ~trajectory (latched),
//         ~markers, ~corridor, ~corridor_markers (latched), ~robot_markers (live robot).
// Callbacks only store data or enqueue goals; one worker thread solves. A goal that arrives
// while flying replans from the reference state at (now + replan_lead_time).
#include <am_msgs/CoupledTrajectory.h>
#include <am_msgs/EeGoal.h>
#include <am_msgs/PlanResult.h>
#include <am_msgs/PlanToEePose.h>
#include <am_msgs/SensorStatus.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "am_mapping/ros/reason_throttle.h"
#include "am_mapping/shared_map.h"
#include "am_planning/nodelets/planning/planning_action.h"
#include "am_planning/nodelets/planning/planning_config.h"
#include "am_planning/nodelets/planning/planning_corridor.h"
#include "am_planning/nodelets/planning/planning_messages.h"
#include "am_planning/nodelets/planning/planning_online.h"
#include "am_planning/nodelets/planning/planning_tuning.h"
#include "am_planning/nodelets/planning/planning_visualization.h"
#include "am_planning/planner/goal_queue.h"
#include "am_planning/planner/planner.h"
#include "am_planning/ros/trajectory_conversions.h"
#include "am_planning/safety/map_guard.h"

namespace am_planning {

using namespace ros_adapter;  // NOLINT: the adapter's own helpers

class PlanningNodelet : public nodelet::Nodelet {
 public:
  ~PlanningNodelet() override {
    action_.reset();  // ends a running action goal while the worker still answers
    if (queue_) queue_->stop();
    if (worker_.joinable()) worker_.join();
    if (service_spinner_) service_spinner_->stop();
  }

 private:
  using Reply = PlanReply;
  struct Job {
    uint32_t goal_id{0};
    GoalRequest request;
    bool execute{true};
    std::shared_ptr<std::promise<Reply>> reply;  ///< set by submit() (service and action)
    GoalFromStart goal_from_start;               ///< set by the action's cancel (its stop plan)
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    config_ = loadPlanningConfig(pnh, getName());  // throws (nodelet fails to load) on bad params
    queue_ = std::make_unique<GoalQueue<Job>>(static_cast<std::size_t>(config_.max_queued_goals));
    PlannerConfig poly = config_.planner, sphere = config_.planner;
    poly.envelope = Envelope::kPolyhedron;
    sphere.envelope = Envelope::kSphere;
    planners_[0] = std::make_unique<CoupledPlanner>(config_.robot, poly);
    planners_[1] = std::make_unique<CoupledPlanner>(config_.robot, sphere);
    shared_map_ = am_mapping::SharedMap::registry(config_.shared_map_name);
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);

    result_pub_ = pnh.advertise<am_msgs::PlanResult>("result", 200);  // a goal flood answers each goal
    trajectory_pub_ = pnh.advertise<am_msgs::CoupledTrajectory>("trajectory", 1, true);
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    corridor_pub_ = pnh.advertise<am_msgs::Corridor>("corridor", 1, true);
    corridor_markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("corridor_markers", 1, true);
    robot_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("robot_markers", 1, true);

    odom_sub_ = nh.subscribe(config_.odom_topic, 10, &PlanningNodelet::onOdometry, this);
    joints_sub_ = nh.subscribe(config_.joint_state_topic, 10, &PlanningNodelet::onJointState, this);
    if (!config_.bridge_plan_topic.empty())
      bridge_sub_ = nh.subscribe(config_.bridge_plan_topic, 10, &PlanningNodelet::onBridgePlan, this);
    pose_goal_sub_ = pnh.subscribe("ee_goal", 10, &PlanningNodelet::onPoseGoal, this);
    full_goal_sub_ = pnh.subscribe("ee_goal_full", 10, &PlanningNodelet::onFullGoal, this);
    robot_timer_ = nh.createTimer(ros::Duration(1.0 / config_.viz.robot_rate), &PlanningNodelet::onRobotTimer, this);

    // The service waits for its job: give it its own queue and thread, so waiting never
    // blocks the manager's shared callback threads.
    ros::NodeHandle service_nh(pnh);
    service_nh.setCallbackQueue(&service_queue_);
    service_ = service_nh.advertiseService("plan_to_ee_pose", &PlanningNodelet::onPlanService, this);
    service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
    service_spinner_->start();
    // planning/execute_ee_goal (planning_action.cpp): goals through submit(), like the service.
    ExecuteEeGoalServer::Hooks hooks;
    hooks.submit = [this](const am_msgs::EeGoal& g, bool execute, GoalFromStart f) { return submit(g, execute, f); };
    hooks.measured_state = [this] {
      std::lock_guard<std::mutex> lock(state_mutex_);
      return state_;
    };
    action_ = std::make_unique<ExecuteEeGoalServer>(pnh, config_, getName(), std::move(hooks));
    if (config_.online.enabled) startOnline(pnh);
    tuner_ = std::make_unique<PlanningTuner>(nh, pnh, config_, config_.bridge_envelope_topic, getName());

    // Map-change guard: a new map revision re-checks the remaining active trajectory (worker).
    map_guard_timer_ = nh.createWallTimer(ros::WallDuration(0.1), &PlanningNodelet::onMapGuardTimer, this);
    worker_ = std::thread(&PlanningNodelet::workerLoop, this);
    NODELET_INFO_STREAM(getName() << ": planning on shared map '" << config_.shared_map_name << "', state from "
                                  << config_.odom_topic << " + " << config_.joint_state_topic);
  }

  /// With a sensor: the receding-horizon flight (planning_online.h) on this worker.
  void startOnline(ros::NodeHandle& pnh) {
    OnlineFlight::Hooks h;
    h.start_at = [this](const ros::Time& t0) {
      MeasuredState measured;
      BridgeReport bridge;
      {
        std::lock_guard<std::mutex> lock(state_mutex_);
        measured = state_;
        bridge = bridge_report_;
      }
      std::string note;
      const ActivePlan flown = flownPlan(recent_, bridge, ros::Time::now(), 0.3, &note);
      return chooseStart(measured, flown, t0, config_.robot, config_.reference_tolerance);
    };
    h.send = [this](const CoupledTrajectory& t, const ros::Time& stamp, uint32_t goal_id, const GoalRequest& r) {
      return send(t, stamp, goal_id, r);
    };
    h.publish_result = [this](const am_msgs::PlanResult& r) { publishResult(r); };
    h.publish_corridor = [this](const am_mapping::CorridorResult& c, const ros::Time& t) { publishCorridor(c, t); };
    h.state_problem = [this](const ros::Time& now) {
      std::lock_guard<std::mutex> lock(state_mutex_);
      return stateProblem(state_, now);
    };
    const CoupledPlanner* planners[2] = {planners_[0].get(), planners_[1].get()};
    online_ = std::make_unique<OnlineFlight>(pnh, config_, shared_map_, planners, std::move(h));
    if (!config_.online.sensor_status_topic.empty())
      sensor_status_sub_ = getNodeHandle().subscribe<am_msgs::SensorStatus>(
          config_.online.sensor_status_topic, 5, [this](const am_msgs::SensorStatus::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(state_mutex_);
            sensor_status_ = *m;
          });
    NODELET_INFO_STREAM(getName() << ": online: committing only to observed free space, replanning every "
                                  << config_.online.horizon.replan_period_s << " s");
  }

  // ---- callbacks: store data, enqueue goals ----
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::string why;
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!storeOdometry(*msg, ros::Time::now(), &state_, &why) && input_warnings_.pass(why))
      NODELET_WARN("%s: ignored", why.c_str());
  }

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    std::string why;
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!storeJointState(*msg, config_.joint_names, ros::Time::now(), &state_, &why) && input_warnings_.pass(why))
      NODELET_WARN("%s: ignored", why.c_str());
  }

  void onBridgePlan(const std_msgs::UInt32::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    bridge_report_.known = true;
    bridge_report_.plan_id = msg->data;
  }

  void onPoseGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    Job job;
    job.goal_id = next_goal_id_++;
    std::string why;
    if (!goalFromPose(*msg, config_.ee_goal_direction, config_.planner.envelope, &job.request, &why))
      return publishResult(failureResult(job.goal_id, am_msgs::PlanResult::INVALID_REQUEST, why, config_.frame_id,
                                         ros::Time::now()));
    enqueue(std::move(job));
  }

  void onFullGoal(const am_msgs::EeGoal::ConstPtr& msg) {
    Job job;
    job.goal_id = next_goal_id_++;
    std::string why;
    if (!goalFromMsg(*msg, &job.request, &why))
      return publishResult(failureResult(job.goal_id, am_msgs::PlanResult::INVALID_REQUEST, why, config_.frame_id,
                                         ros::Time::now()));
    enqueue(std::move(job));
  }

  bool onPlanService(am_msgs::PlanToEePose::Request& req, am_msgs::PlanToEePose::Response& res) {
    Reply r = submit(req.goal, req.execute, GoalFromStart()).get();
    res.result = r.result;
    res.trajectory = r.trajectory;
    return true;
  }

  /// Validates and queues a goal; the future is always fulfilled (by the worker, a refusal,
  /// a full queue or shutdown). Used by the service and the action server.
  std::future<Reply> submit(const am_msgs::EeGoal& goal, bool execute, GoalFromStart goal_from_start) {
    Job job;
    job.goal_id = next_goal_id_++;
    job.execute = execute;
    job.goal_from_start = std::move(goal_from_start);
    job.reply = std::make_shared<std::promise<Reply>>();
    std::future<Reply> reply = job.reply->get_future();
    std::string why;
    if (!goalFromMsg(goal, &job.request, &why)) {
      Reply r{failureResult(job.goal_id, am_msgs::PlanResult::INVALID_REQUEST, why, config_.frame_id, ros::Time::now()),
              {}};
      publishResult(r.result);
      job.reply->set_value(std::move(r));
      return reply;
    }
    enqueue(std::move(job));
    return reply;
  }

  /// False (and the goal's result published) when the queue is full or shutting down.
  bool enqueue(Job job) {
    const GoalQueue<Job>::Push pushed = queue_->push(&job);
    if (pushed == GoalQueue<Job>::Push::kQueued) return true;
    auto r = failureResult(job.goal_id, am_msgs::PlanResult::INVALID_REQUEST,
                           pushed == GoalQueue<Job>::Push::kStopping
                               ? "planner is shutting down"
                               : "too many goals queued (max_queued_goals " +
                                     std::to_string(config_.max_queued_goals) + ")",
                           config_.frame_id, ros::Time::now());
    if (job.reply) job.reply->set_value(Reply{r, {}});
    publishResult(r);
    return false;
  }

  void onRobotTimer(const ros::TimerEvent&) {
    MeasuredState s;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      s = state_;
    }
    if (!s.has_odom || !s.has_joints) return;
    robot_pub_.publish(robotMarkers(config_.robot, s.position, s.orientation.toRotationMatrix(), s.joints, config_.viz,
                                    config_.frame_id, ros::Time::now()));
  }

  void onMapGuardTimer(const ros::WallTimerEvent&) {
    uint64_t revision = 0;
    {
      const am_mapping::SharedMap::ReadHandle map = shared_map_->read();
      if (!map) return;
      revision = map->revision();
    }
    queue_->mapRevision(revision);  // the first one is the map every plan was made on
  }

  // ---- worker ----
  void workerLoop() {
    for (;;) {
      Job job;
      const GoalQueue<Job>::Next next =
          online_ && online_->active() ? queue_->nextWithin(&job, online_->secondsToTick()) : queue_->next(&job);
      if (next == GoalQueue<Job>::Next::kStopped) break;
      applyTuning();
      if (next == GoalQueue<Job>::Next::kMapChanged) {  // before any queued goal
        guardMapChange();
        if (online_) online_->mapChanged();
        continue;
      }
      if (next == GoalQueue<Job>::Next::kTimeout) {
        am_msgs::SensorStatus sensor;
        {
          std::lock_guard<std::mutex> lock(state_mutex_);
          sensor = sensor_status_;
        }
        online_->sensorStatus(sensor.status, sensor.reason);
        online_->tick();
        continue;
      }
      if (online_ && startOnlineGoal(&job)) continue;
      Reply reply = solve(job);
      publishResult(reply.result);
      if (job.reply) job.reply->set_value(std::move(reply));
    }
    // Shutdown: unblock waiting service calls (no publishing from a dying nodelet).
    for (Job& j : queue_->takeAll())
      if (j.reply)
        j.reply->set_value(Reply{failureResult(j.goal_id, am_msgs::PlanResult::INVALID_REQUEST,
                                               "planner is shutting down", config_.frame_id, ros::Time::now()),
                                 {}});
  }

  /// With a sensor, an executed goal flies online (its reply waits for its end); a cancel's
  /// stop plan or a plan-only request supersedes or bypasses it. True when taken.
  bool startOnlineGoal(Job* job) {
    if (job->goal_from_start || !job->execute) {
      if (job->goal_from_start) online_->supersede("cancelled");
      return false;
    }
    std::string why;
    if (!toPlanningFrame(&job->request, &why)) return false;  // solve() refuses it with the same reason
    online_->start(job->goal_id, job->request, job->reply);
    return true;
  }

  /// The map changed: re-check the rest of the trajectory the bridge flies (hull vs occupied
  /// voxels, map_guard.h); when it now collides, replan to its goal from the reference at
  /// now + replan_lead_time (with a sensor: an online replan, committed to observed free space
  /// only); when that fails or is late, send a braking trajectory to rest. Either is reported
  /// on ~result with the flown goal's id (SUCCESS: replanned, STOPPED: braking).
  void guardMapChange() {
    BridgeReport bridge;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      bridge = bridge_report_;
    }
    const ros::Time now = ros::Time::now();
    std::string note;
    const ActivePlan flown = flownPlan(recent_, bridge, now, 0.3, &note);
    const double t_now = flown.valid ? (now - flown.start).toSec() : 0.0;
    if (!flown.valid || t_now >= flown.trajectory.duration()) return;  // nothing in flight
    MapCollision hit;
    {
      const am_mapping::SharedMap::ReadHandle map = shared_map_->read();
      if (!map) return;
      hit = firstMapCollision(config_.robot, flown.trajectory, t_now, flown.trajectory.duration(), *map);
    }
    if (!hit.collides) {
      NODELET_INFO_STREAM(getName() << ": map changed: the rest of plan " << flown.plan_id << " is still clear");
      return;
    }
    std::ostringstream why;
    why << "map changed: plan " << flown.plan_id << " would touch an occupied voxel at ["
        << hit.voxel.transpose() << "] in " << hit.t - t_now << " s";
    NODELET_WARN_STREAM(getName() << ": " << why.str() << ": replanning");
    std::string failed;
    if (replanAfterContact(flown, &failed)) {
      return publishResult(failureResult(flown.goal_id, am_msgs::PlanResult::SUCCESS,
                                         why.str() + "; replanned as plan " + std::to_string(plan_id_),
                                         config_.frame_id, ros::Time::now()));
    }
    why << "; replanning failed (" << failed << ")";
    brake(flown, why.str());
  }

  /// The guard's replan of the flown goal; false with the reason when nothing new was sent.
  bool replanAfterContact(const ActivePlan& flown, std::string* why) {
    const uint32_t before = plan_id_;
    if (online_ && online_->active()) {
      online_->mapChanged();  // the flown plan meets the map: replans at once
      if (plan_id_ != before) return true;
      *why = "no trajectory could be committed to observed free space";
      return false;
    }
    Job job;  // the same goal, from the reference a lead time ahead (solve() checks lateness)
    job.goal_id = flown.goal_id;
    job.request = flown.request;
    Reply replan = solve(job);
    if (replan.result.status == am_msgs::PlanResult::SUCCESS) return true;
    *why = replan.result.reason;
    return false;
  }

  /// Brake: from the reference shortly ahead, to rest within the limits, checked on the map.
  void brake(const ActivePlan& flown, const std::string& reason) {
    const ros::Time tb = ros::Time::now() + ros::Duration(0.1);
    const CoupledTrajectory stop = brakingTrajectory(
        flown.trajectory.sample(config_.robot, (tb - flown.start).toSec()), config_.planner.limits);
    MapCollision brake_hit;
    {
      const am_mapping::SharedMap::ReadHandle map = shared_map_->read();
      if (map) brake_hit = firstMapCollision(config_.robot, stop, 0.0, stop.duration(), *map);
    }
    const uint32_t id = send(stop, tb, flown.goal_id, flown.request);
    std::ostringstream why;
    why << reason << ": braking to rest in " << stop.duration() << " s as plan " << id
        << (brake_hit.collides ? " (the braking path itself touches the map!)" : " (clear of the map)");
    NODELET_ERROR_STREAM(getName() << ": " << why.str());
    publishResult(
        failureResult(flown.goal_id, am_msgs::PlanResult::STOPPED, why.str(), config_.frame_id, ros::Time::now()));
  }

  /// Publishes a trajectory to the bridge from `stamp` as a new plan; returns its plan id.
  uint32_t send(const CoupledTrajectory& trajectory, const ros::Time& stamp, uint32_t goal_id,
                const GoalRequest& request) {
    ros_conv::TrajectoryMsgInfo info;
    info.frame_id = config_.frame_id;
    info.start = stamp;
    info.joint_names = config_.joint_names;
    info.plan_id = ++plan_id_;
    info.goal_id = goal_id;
    trajectory_pub_.publish(ros_conv::toMsg(trajectory, info));
    remember(trajectory, stamp, info.plan_id, goal_id, request);
    return info.plan_id;
  }

  /// Live tuning (planning_tuning.h): the settings changed since the last plan, applied to
  /// the same planner objects (the online flight and the action hold pointers to them).
  void applyTuning() {
    TunedSettings s;
    if (!tuner_->take(&s)) return;
    PlannerConfig poly = s.planner, sphere = s.planner;
    poly.envelope = Envelope::kPolyhedron;
    sphere.envelope = Envelope::kSphere;
    *planners_[0] = CoupledPlanner(config_.robot, poly);
    *planners_[1] = CoupledPlanner(config_.robot, sphere);
    config_.replan_lead_time = s.replan_lead_time;
    action_->setStopLimits(s.planner.limits);
    if (online_) online_->setHorizonConfig(s.horizon);
  }

  Reply solve(Job& job) {
    const ros::Time begin = ros::Time::now();
    std::string why;
    if (!toPlanningFrame(&job.request, &why)) return failure(job, am_msgs::PlanResult::INVALID_REQUEST, why);

    MeasuredState measured;
    BridgeReport bridge;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      measured = state_;
      bridge = bridge_report_;
    }
    const std::string state_problem = stateProblem(measured, begin);
    if (!state_problem.empty()) return failure(job, kStatusNoState, state_problem);

    if (!measured.odom_frame.empty() && measured.odom_frame != config_.frame_id)
      NODELET_WARN_STREAM_THROTTLE(10.0, getName() << ": odometry is in frame '" << measured.odom_frame
                                                   << "', planning in '" << config_.frame_id << "': they must agree");
    const ros::Time t0 = begin + ros::Duration(config_.replan_lead_time);
    std::string flown_note;
    const ActivePlan flown = flownPlan(recent_, bridge, begin, 0.3, &flown_note);
    if (!flown_note.empty()) NODELET_WARN_STREAM(getName() << ": " << flown_note);
    const StartChoice start = chooseStart(measured, flown, t0, config_.robot, config_.reference_tolerance);
    if (!start.note.empty()) NODELET_WARN_STREAM(getName() << ": " << start.note);
    const CoupledPlanner* chosen = planners_[job.request.envelope == Envelope::kSphere ? 1 : 0].get();
    if (job.goal_from_start && !(chosen = job.goal_from_start(start, &job.request, &why)))
      return failure(job, am_msgs::PlanResult::INVALID_REQUEST, why);

    PlanRequest request;
    request.start = start.start;
    request.goal = job.request.goal;
    PlanResult result;
    if (!planOnSharedMap(*chosen, request, &result))
      return failure(job, kStatusNoMap, "no map in shared map '" + config_.shared_map_name + "' yet");
    const ros::Time done = ros::Time::now();
    Reply reply;
    reply.result = resultToMsg(job.goal_id, result, config_.robot, config_.frame_id, done);
    publishCorridor(result.corridor, done);
    if (!result.ok()) {
      NODELET_WARN_STREAM(getName() << ": goal " << job.goal_id << ": " << toString(result.status) << ": "
                                    << result.reason);
      // The robot keeps flying the active trajectory: keep drawing it; otherwise show the goal.
      if (!active_.valid) markers_pub_.publish(goalOnlyMarkers(job.request.goal, config_.viz, config_.frame_id, done));
      return reply;
    }
    return deliver(job, result, start, begin, t0, done, std::move(reply));
  }

  Reply failure(const Job& job, uint8_t status, const std::string& why) {
    NODELET_WARN_STREAM(getName() << ": goal " << job.goal_id << " failed: " << why);
    return Reply{failureResult(job.goal_id, status, why, config_.frame_id, ros::Time::now()), {}};
  }

  /// Empty when the measured state is complete and fresh at `now`, else what is wrong with it.
  std::string stateProblem(const MeasuredState& measured, const ros::Time& now) const {
    if (!measured.has_odom || !measured.has_joints)
      return std::string("no ") + (measured.has_odom ? "joint state on " : "odometry on ") +
             (measured.has_odom ? config_.joint_state_topic : config_.odom_topic) + " yet";
    const double odom_age = (now - measured.odom_stamp).toSec();
    const double joints_age = (now - measured.joints_stamp).toSec();
    if (odom_age > config_.state_timeout || joints_age > config_.state_timeout)
      return "stale state: odometry " + std::to_string(odom_age) + " s, joint states " + std::to_string(joints_age) +
             " s old (state_timeout " + std::to_string(config_.state_timeout) + " s)";
    return "";
  }

  /// Plans on the shared map under its shared lock; false when there is no map yet.
  bool planOnSharedMap(const CoupledPlanner& planner, const PlanRequest& request, PlanResult* result) {
    const am_mapping::SharedMap::ReadHandle map = shared_map_->read();  // shared lock, no copy
    if (!map) return false;
    try {
      *result = planner.plan(request, *map);
    } catch (const std::exception& e) {
      result->status = PlanStatus::kSolverFailure;
      result->reason = std::string("planner threw: ") + e.what();
    }
    return true;
  }

  /// A successful plan (solved from `begin` to `done`, its start state sampled at t0): stamped,
  /// sent to the bridge when the job executes, and drawn; a replan in flight that ended too
  /// late is refused.
  Reply deliver(const Job& job, const PlanResult& result, const StartChoice& start, const ros::Time& begin,
                const ros::Time& t0, const ros::Time& done, Reply reply) {
    // Continuity: a replan in flight must start exactly at t0, where its start state was
    // sampled; a plan from rest may be shifted to start a little after the solve ends.
    ros::Time stamp = t0;
    if (start.in_motion) {
      if (done > t0 + ros::Duration(config_.late_tolerance)) {
        reply.result.status = am_msgs::PlanResult::TIME_LIMIT;
        reply.result.reason = "the replan took " + std::to_string((done - begin).toSec()) +
                              " s, longer than replan_lead_time " + std::to_string(config_.replan_lead_time) +
                              " s: keeping the current trajectory";
        NODELET_WARN_STREAM(getName() << ": goal " << job.goal_id << ": " << reply.result.reason);
        return reply;
      }
    } else if (stamp < done + ros::Duration(0.05)) {
      stamp = done + ros::Duration(0.05);
    }
    ros_conv::TrajectoryMsgInfo info;
    info.frame_id = config_.frame_id;
    info.start = stamp;
    info.joint_names = config_.joint_names;
    info.plan_id = job.execute ? ++plan_id_ : plan_id_;
    info.goal_id = job.goal_id;
    reply.trajectory = ros_conv::toMsg(result.trajectory, info);
    if (job.execute) {
      remember(result.trajectory, stamp, info.plan_id, job.goal_id, job.request);
      trajectory_pub_.publish(reply.trajectory);
    }
    markers_pub_.publish(
        planMarkers(result.trajectory, config_.robot, job.request.goal, config_.viz, config_.frame_id, done));
    NODELET_INFO_STREAM(getName() << ": goal " << job.goal_id << " planned in " << result.stats.total_time_ms
                                  << " ms: T = " << result.stats.arrival_time_s << " s, " << result.stats.segments
                                  << " segments, from " << (start.from_reference ? "the reference" : "the measured state")
                                  << (job.execute ? "" : " (not executed)"));
    return reply;
  }

  /// A trajectory sent to the bridge becomes the active plan (and one of the recent ones).
  void remember(const CoupledTrajectory& trajectory, const ros::Time& start, uint32_t plan_id, uint32_t goal_id,
                const GoalRequest& request) {
    active_.trajectory = trajectory;
    active_.start = start;
    active_.valid = true;
    active_.plan_id = plan_id;
    active_.goal_id = goal_id;
    active_.published = ros::Time::now();
    active_.request = request;
    recent_.push_back(active_);
    while (recent_.size() > 8) recent_.pop_front();
  }

  /// Goals given in another frame are transformed into frame_id with TF.
  bool toPlanningFrame(GoalRequest* r, std::string* why) { return goalToFrame(tf_buffer_, config_.frame_id, r, why); }

  void publishCorridor(const am_mapping::CorridorResult& corridor, const ros::Time& stamp) {
    corridor_pub_.publish(corridorToMsg(corridor, config_.frame_id, stamp));
    corridor_markers_pub_.publish(corridorMarkers(corridor, config_.viz, config_.frame_id, stamp));
  }

  void publishResult(const am_msgs::PlanResult& r) { result_pub_.publish(r); }

  PlanningConfig config_;
  std::unique_ptr<CoupledPlanner> planners_[2];  ///< polyhedron, sphere
  std::shared_ptr<am_mapping::SharedMap> shared_map_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  ros::Publisher result_pub_, trajectory_pub_, markers_pub_, corridor_pub_, corridor_markers_pub_, robot_pub_;
  ros::Subscriber odom_sub_, joints_sub_, pose_goal_sub_, full_goal_sub_, bridge_sub_;
  ros::Timer robot_timer_;
  ros::CallbackQueue service_queue_;
  ros::ServiceServer service_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
  std::unique_ptr<ExecuteEeGoalServer> action_;
  std::unique_ptr<OnlineFlight> online_;  ///< with a sensor only (worker thread)
  std::unique_ptr<PlanningTuner> tuner_;  ///< live tuning; taken by the worker before each plan
  ros::Subscriber sensor_status_sub_;
  am_msgs::SensorStatus sensor_status_;   ///< the mapping's, under state_mutex_ (OK until one arrives)

  std::mutex state_mutex_;
  MeasuredState state_;
  BridgeReport bridge_report_;  ///< under state_mutex_
  am_mapping::ros_util::ReasonThrottle input_warnings_;  ///< bad odometry / joint states, per reason

  std::unique_ptr<GoalQueue<Job>> queue_;  ///< callbacks -> worker (goal_queue.h)
  std::thread worker_;
  ros::WallTimer map_guard_timer_;
  std::atomic<uint32_t> next_goal_id_{1};

  // Touched by the worker thread only.
  ActivePlan active_;
  std::deque<ActivePlan> recent_;  ///< the last published plans, oldest first (which one flies: ~active_plan)
  uint32_t plan_id_{0};
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::PlanningNodelet, nodelet::Nodelet)
