// Bridge nodelet: streams the active coupled trajectory to PX4 (through mavros) and to the
// arm's Dynamixel servos. Thin adapter around am_planning::SetpointSampler.
//
// Threading: every subscription and the sampling timer live on this nodelet's OWN callback
// queue, served by its own single-threaded AsyncSpinner, so nothing in the manager's shared
// queue (a planning solve, a slow callback of another nodelet) can delay a setpoint. One
// thread means the sampler needs no lock. Callbacks only store the latest message; the
// timer does the work.
//
// The stream timer is a steady (monotonic wall-clock) timer, immune to system clock steps; on
// /use_sim_time it is a ROS-time timer instead, so the stream keeps rate_hz in simulated time
// when the clock runs faster or slower than the wall clock (the simulator's clock/time_scale).
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt32.h>
#include <tf2_eigen/tf2_eigen.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <am_msgs/CoupledTrajectory.h>
#include <am_planning/BridgeEnvelopeConfig.h>
#include <dynamic_reconfigure/server.h>

#include <cmath>
#include <memory>
#include <vector>

#include "am_planning/execution/setpoint_sampler.h"
#include "am_planning/nodelets/bridge/bridge_config.h"
#include "am_planning/ros/mavros_position_target.h"
#include "am_planning/ros/mavros_state.h"
#include "am_planning/ros/own_callback_thread.h"
#include "am_planning/ros/robot_params.h"
#include "am_planning/ros/trajectory_conversions.h"
#include "am_planning/ros/tuning_messages.h"

namespace am_planning {

using mavros_wire::PositionTarget;

class BridgeNodelet : public nodelet::Nodelet {
 public:
  ~BridgeNodelet() override {
    callbacks_.stop();
    timer_.stop();
    sim_timer_.stop();
  }

 private:
  void onInit() override {
    // Handles on our own queue: subscriptions and timer never touch the manager's queue.
    nh_ = callbacks_.handle(getNodeHandle());
    pnh_ = callbacks_.handle(getPrivateNodeHandle());
    config_ = ros_adapter::loadBridgeConfig(pnh_, getName());
    sampler_ = std::make_unique<SetpointSampler>(config_.sampler);
    // Default: the short trajectory lasts 1.5 stream periods, so dynamixel_workbench (which
    // drops trajectories arriving while one runs) runs every other one with half a period of
    // timing margin either way.
    arm_dt_ = config_.arm_point_dt > 0.0 ? config_.arm_point_dt : 0.75 / config_.rate_hz;

    if (config_.setpoint_mode == ros_adapter::SetpointMode::kRaw)
      setpoint_pub_ = nh_.advertise<PositionTarget>(config_.setpoint_raw_topic, 10);
    else
      setpoint_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(config_.setpoint_position_topic, 10);
    arm_pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>(config_.joint_trajectory_topic, 10);
    status_pub_ = pnh_.advertise<std_msgs::String>("status", 10, true);
    refused_pub_ = pnh_.advertise<std_msgs::UInt32>("refused_count", 1, true);
    active_plan_pub_ = pnh_.advertise<std_msgs::UInt32>("active_plan", 1, true);
    publishRefusedCount();
    startLiveEnvelope();

    traj_sub_ = pnh_.subscribe("trajectory", 5, &BridgeNodelet::onTrajectory, this);
    odom_sub_ = nh_.subscribe(config_.odom_topic, 5, &BridgeNodelet::onOdometry, this,
                              ros::TransportHints().tcpNoDelay());
    joint_sub_ = nh_.subscribe(config_.joint_state_topic, 5, &BridgeNodelet::onJointState, this,
                               ros::TransportHints().tcpNoDelay());
    if (config_.gate_on_offboard)
      state_sub_ = nh_.subscribe(config_.state_topic, 5, &BridgeNodelet::onState, this);
    if (ros::Time::isSimTime())
      sim_timer_ = pnh_.createTimer(ros::Duration(1.0 / config_.rate_hz), &BridgeNodelet::onSimTimer, this);
    else
      timer_ = pnh_.createSteadyTimer(ros::WallDuration(1.0 / config_.rate_hz), &BridgeNodelet::onTimer, this);
    callbacks_.start();
    NODELET_INFO_STREAM(getName() << ": streaming at " << config_.rate_hz << " Hz to "
                                  << (config_.setpoint_mode == ros_adapter::SetpointMode::kRaw
                                          ? config_.setpoint_raw_topic
                                          : config_.setpoint_position_topic)
                                  << " and " << config_.joint_trajectory_topic);
  }

  // ---- live envelope (dynamic_reconfigure; its service runs on this nodelet's own thread) ----
  void startLiveEnvelope() {
    envelope_pub_ = pnh_.advertise<am_msgs::Envelope>("envelope", 1, true);
    tuning_pub_ = pnh_.advertise<am_msgs::TuningStatus>("tuning_status", 1, true);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<BridgeEnvelopeConfig>>(reconfigure_mutex_, pnh_);
    reconfigure_->updateConfig(toReconfigure(sampler_->loadedLimits()));  // from YAML, never the .cfg defaults
    reconfigure_->setCallback([this](BridgeEnvelopeConfig& c, uint32_t) { onReconfigure(c); });
  }

  static BridgeEnvelopeConfig toReconfigure(const DynamicLimits& l) {
    BridgeEnvelopeConfig c;
    c.v_max_x = l.v_max.x();
    c.v_max_y = l.v_max.y();
    c.v_max_z = l.v_max.z();
    c.a_max_x = l.a_max.x();
    c.a_max_y = l.a_max.y();
    c.a_max_z = l.a_max.z();
    c.yaw_rate_max = l.yaw_rate_max;
    return c;
  }

  void onReconfigure(BridgeEnvelopeConfig& c) {
    DynamicLimits live = sampler_->liveLimits();
    live.v_max = Eigen::Vector3d(c.v_max_x, c.v_max_y, c.v_max_z);
    live.a_max = Eigen::Vector3d(c.a_max_x, c.a_max_y, c.a_max_z);
    live.yaw_rate_max = c.yaw_rate_max;
    const std::string why = sampler_->setLiveLimits(live);
    const ros::Time now = ros::Time::now();
    if (!why.empty()) {
      c = toReconfigure(sampler_->liveLimits());  // the server reports (and keeps) the previous values
      NODELET_WARN_STREAM(getName() << ": envelope change refused: " << why);
      tuning_pub_.publish(ros_conv::tuningStatus(false, why, now));
      return;
    }
    const std::string text = ros_conv::limitsText(sampler_->liveLimits());
    NODELET_INFO_STREAM(getName() << ": envelope for trajectories offered from now on: " << text);
    tuning_pub_.publish(ros_conv::tuningStatus(true, text, now));
    envelope_pub_.publish(ros_conv::envelopeToMsg(sampler_->loadedLimits(), sampler_->liveLimits(), now));
  }

  void onTrajectory(const am_msgs::CoupledTrajectory::ConstPtr& msg) {
    if (pending_trajs_.size() >= kMaxPendingTrajectories) {
      ++refused_count_;
      NODELET_WARN_THROTTLE(1.0, "plan %u refused: more than %zu trajectories arrived within one period", msg->plan_id,
                            kMaxPendingTrajectories);
      refusal_ = "plan " + std::to_string(msg->plan_id) + " refused: more than " +
                 std::to_string(kMaxPendingTrajectories) + " trajectories within one period; " +
                 std::to_string(refused_count_) + " refused so far";
      publishRefusedCount();
      return;
    }
    pending_trajs_.push_back(msg);
  }

  // ---- callbacks: check and store only (every message is checked, even one replaced by a
  // newer one before the next cycle) ----
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& p = msg->pose.pose.position;
    const auto& q = msg->pose.pose.orientation;
    const Eigen::Vector4d quat(q.x, q.y, q.z, q.w);
    if (!Eigen::Vector3d(p.x, p.y, p.z).allFinite() || !quat.allFinite() || quat.norm() < 1e-6) {
      NODELET_WARN_THROTTLE(5.0, "odometry with a non-finite position or orientation (or a zero quaternion): ignored");
      return;
    }
    odom_ = msg;
  }

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    const int n = static_cast<int>(config_.joint_names.size());
    JointVector q(n);
    int found = 0;
    for (int j = 0; j < n; ++j)
      for (std::size_t i = 0; i < msg->name.size() && i < msg->position.size(); ++i)
        if (msg->name[i] == config_.joint_names[static_cast<size_t>(j)]) {
          q(j) = msg->position[i];
          ++found;
          break;
        }
    if (found != n) {
      NODELET_WARN_THROTTLE(5.0, "joint state without positions of joints %s: ignored",
                            ros_adapter::joinNames(config_.joint_names).c_str());
    } else if (!q.allFinite()) {
      NODELET_WARN_THROTTLE(5.0, "joint state with non-finite positions: ignored");
    } else {
      joints_q_ = q;
      has_joints_ = true;
    }
  }

  void onState(const mavros_wire::State::ConstPtr& msg) { state_ = msg; }

  // ---- the stream ----
  void onTimer(const ros::SteadyTimerEvent&) { tick(); }
  void onSimTimer(const ros::TimerEvent&) { tick(); }

  void tick() {
    const ros::Time stamp = ros::Time::now();
    const double now = stamp.toSec();
    absorbInputs(now);
    const Setpoint sp = sampler_->sample(now);
    if (sp.valid) publishMultirotor(sp, stamp);
    publishArm(now, stamp);
    publishStatus(sp.status, now);
    if (sampler_->committedPlan() != active_plan_ || !active_plan_sent_) {
      active_plan_ = sampler_->committedPlan();
      active_plan_sent_ = true;
      std_msgs::UInt32 m;
      m.data = active_plan_;
      active_plan_pub_.publish(m);
    }
  }

  void absorbInputs(double now) {
    if (odom_) {
      const auto& p = odom_->pose.pose.position;
      const auto& q = odom_->pose.pose.orientation;
      const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
      // A stamp from the future (a wrong clock) must not keep stale odometry "fresh".
      const double t = odom_->header.stamp.isZero() ? now : std::min(now, odom_->header.stamp.toSec());
      sampler_->updateOdometry(Eigen::Vector3d(p.x, p.y, p.z), yaw, t);
      odom_.reset();
    }
    if (state_) {
      sampler_->updateFcuMode(state_->mode == mavros_wire::State::MODE_PX4_OFFBOARD);
      state_.reset();
    }
    if (has_joints_) {
      sampler_->updateJoints(joints_q_, now);
      has_joints_ = false;
    }
    // Every trajectory that arrived gets an answer, in order (the last accepted one wins).
    for (const auto& msg : pending_trajs_) {
      const am_msgs::CoupledTrajectory& m = *msg;
      CoupledTrajectory traj;
      std::string why;
      if (m.header.frame_id != config_.frame_id) {
        why = "frame '" + m.header.frame_id + "' is not '" + config_.frame_id + "'";
      } else if (!m.joint_names.empty() && m.joint_names != config_.joint_names) {
        why = "joint names do not match the configured " + ros_adapter::joinNames(config_.joint_names);
      } else if (m.durations.size() > static_cast<std::size_t>(config_.sampler.guard.max_segments)) {
        why = std::to_string(m.durations.size()) + " segments, more than max_segments " +
              std::to_string(config_.sampler.guard.max_segments);  // before allocating them
      } else if (ros_conv::fromMsg(m, &traj, &why)) {
        why = sampler_->offerTrajectory(std::move(traj), m.plan_id, m.header.stamp.toSec(), now);
      }
      if (why.empty()) {
        NODELET_INFO("plan %u accepted: %.2f s, starts in %.2f s", m.plan_id, trajectoryDuration(m),
                     m.header.stamp.toSec() - now);
        refusal_.clear();
      } else {
        ++refused_count_;
        NODELET_WARN("plan %u refused whole (%u refused so far): %s", m.plan_id, refused_count_, why.c_str());
        refusal_ = "plan " + std::to_string(m.plan_id) + " refused: " + why + "; " + std::to_string(refused_count_) +
                   " refused so far";
        publishRefusedCount();
      }
      last_status_.clear();  // report the outcome at once
    }
    pending_trajs_.clear();
  }

  static double trajectoryDuration(const am_msgs::CoupledTrajectory& m) {
    double T = 0.0;
    for (double d : m.durations) T += d;
    return T;
  }

  void publishRefusedCount() {
    std_msgs::UInt32 m;
    m.data = refused_count_;
    refused_pub_.publish(m);
  }

  void publishMultirotor(const Setpoint& sp, const ros::Time& stamp) {
    if (config_.setpoint_mode == ros_adapter::SetpointMode::kRaw) {
      PositionTarget m;
      m.header.stamp = stamp;
      m.header.frame_id = config_.frame_id;
      m.coordinate_frame = PositionTarget::FRAME_LOCAL_NED;  // mavros: values are ENU, it converts
      m.type_mask = mavros_wire::kMaskPosVelAccYawYawRate;
      m.position = tf2::toMsg(sp.position);
      tf2::toMsg(sp.velocity, m.velocity);
      tf2::toMsg(sp.acceleration, m.acceleration_or_force);
      m.yaw = static_cast<float>(sp.yaw);
      m.yaw_rate = static_cast<float>(sp.yaw_rate);
      setpoint_pub_.publish(m);
    } else {
      geometry_msgs::PoseStamped m;
      m.header.stamp = stamp;
      m.header.frame_id = config_.frame_id;
      m.pose.position = tf2::toMsg(sp.position);
      m.pose.orientation.z = std::sin(sp.yaw / 2.0);
      m.pose.orientation.w = std::cos(sp.yaw / 2.0);
      setpoint_pub_.publish(m);
    }
  }

  /// A short trajectory of arm_points points, arm_dt apart, starting one step ahead of now.
  void publishArm(double now, const ros::Time& stamp) {
    trajectory_msgs::JointTrajectory m;
    m.header.stamp = stamp;
    m.joint_names = config_.joint_names;
    for (int k = 1; k <= config_.arm_points; ++k) {
      JointPoint jp;
      if (!sampler_->jointsAt(now + k * arm_dt_, &jp)) return;  // no arm pose known yet
      trajectory_msgs::JointTrajectoryPoint pt;
      pt.positions.assign(jp.position.data(), jp.position.data() + jp.position.size());
      pt.velocities.assign(jp.velocity.data(), jp.velocity.data() + jp.velocity.size());
      pt.time_from_start = ros::Duration(k * arm_dt_);
      m.points.push_back(pt);
    }
    arm_pub_.publish(m);
  }

  void publishStatus(const std::string& status, double now) {
    const std::string text = refusal_.empty() || status.rfind("tracking", 0) == 0 ? status : status + " (" + refusal_ + ")";
    if (text == last_status_ && now - last_status_time_ < 1.0 / config_.status_rate_hz) return;
    if (text != last_status_) NODELET_INFO_STREAM(getName() << ": " << text);
    std_msgs::String m;
    m.data = text;
    status_pub_.publish(m);
    last_status_ = text;
    last_status_time_ = now;
  }

  ros::NodeHandle nh_, pnh_;
  ros_adapter::OwnCallbackThread callbacks_;
  ros_adapter::BridgeConfig config_;
  std::unique_ptr<SetpointSampler> sampler_;
  double arm_dt_{0.02};
  ros::Publisher setpoint_pub_, arm_pub_, status_pub_, refused_pub_, active_plan_pub_, envelope_pub_, tuning_pub_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<BridgeEnvelopeConfig>> reconfigure_;
  ros::Subscriber traj_sub_, odom_sub_, joint_sub_, state_sub_;
  ros::SteadyTimer timer_;
  ros::Timer sim_timer_;  ///< instead of timer_ on /use_sim_time
  // Latest inputs, written by the callbacks, consumed by the timer (same thread).
  static constexpr std::size_t kMaxPendingTrajectories = 5;  ///< per period; more are refused
  std::vector<am_msgs::CoupledTrajectory::ConstPtr> pending_trajs_;
  nav_msgs::Odometry::ConstPtr odom_;
  JointVector joints_q_;  ///< latest valid joint angles (rad, in joint_names' order)
  bool has_joints_{false};
  mavros_wire::State::ConstPtr state_;
  std::string last_status_, refusal_;
  double last_status_time_{0.0};
  uint32_t refused_count_{0};  ///< trajectories refused since start
  uint32_t active_plan_{0};    ///< last published SetpointSampler::committedPlan()
  bool active_plan_sent_{false};
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::BridgeNodelet, nodelet::Nodelet)
