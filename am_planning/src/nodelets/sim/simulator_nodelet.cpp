// Simulator nodelet: stands in for PX4 + mavros + dynamixel_workbench with the real topic
// names. Thin adapter around am_planning::Simulator. Like the bridge, it runs on its own
// callback queue and thread (physics timer + subscriptions), so loaded managers do not
// stall the simulated vehicle.
//
// Accelerated time (clock/time_scale > 0, with /use_sim_time): the simulator is the clock. Each
// physics tick advances simulated time by exactly 1 / physics_rate_hz and publishes it on
// /clock; the ticks come time_scale times faster on the wall clock. Every rate of the stack in
// simulated time stays as configured (the bridge and the other ROS-time timers follow /clock),
// only the wall clock is compressed; a machine too slow for the requested scale slows
// simulated time down, the physics never skips. Once setpoints arrive, the clock waits for them
// (at most clock/max_setpoint_lead_s past the latest), in lockstep with the bridge: a stall of
// the bridge's thread, amplified time_scale times in simulated time, would otherwise look like
// a setpoint gap to the simulated FCU. The soak (tools/bench/soak.py) runs this way; fault
// tests of the setpoint stream run in real time.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/transform_broadcaster.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "am_planning/nodelets/sim/simulator_config.h"
#include "am_planning/ros/mavros_position_target.h"
#include "am_planning/ros/mavros_state.h"
#include "am_planning/ros/own_callback_thread.h"
#include "am_planning/sim/simulator.h"

namespace am_planning {

using mavros_wire::PositionTarget;

class SimulatorNodelet : public nodelet::Nodelet {
 public:
  ~SimulatorNodelet() override {
    callbacks_.stop();
  }

 private:
  void onInit() override {
    nh_ = callbacks_.handle(getNodeHandle());
    pnh_ = callbacks_.handle(getPrivateNodeHandle());
    config_ = ros_adapter::loadSimulatorConfig(pnh_, getName());
    if (config_.time_scale > 0.0) {  // we drive /clock: start it at the wall time
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
      clock_now_ = ros::WallTime::now().toSec();
      publishClock();
    }
    sim_ = std::make_unique<Simulator>(config_.sim, now());

    odom_pub_ = nh_.advertise<nav_msgs::Odometry>(config_.odom_topic, 10);
    pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(config_.pose_topic, 10);
    state_pub_ = nh_.advertise<mavros_wire::State>(config_.state_topic, 10, true);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>(config_.joint_state_topic, 10);
    tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    const auto hints = ros::TransportHints().tcpNoDelay();
    raw_sub_ = nh_.subscribe(config_.setpoint_raw_topic, 20, &SimulatorNodelet::onRaw, this, hints);
    pos_sub_ = nh_.subscribe(config_.setpoint_position_topic, 20, &SimulatorNodelet::onPose, this, hints);
    joint_sub_ = nh_.subscribe(config_.joint_trajectory_topic, 20, &SimulatorNodelet::onJoints, this, hints);
    output_every_ = std::max(1, static_cast<int>(std::lround(config_.physics_rate_hz / config_.output_rate_hz)));
    state_every_ = std::max(1, static_cast<int>(std::lround(config_.physics_rate_hz / config_.state_rate_hz)));
    // Fault injection for tests (std_srvs/SetBool): a pilot takes the FCU out of OFFBOARD,
    // the odometry (odometry, pose and TF) or the joint states stop being published.
    inject_srvs_ = {pnh_.advertiseService("inject/pilot_override", &SimulatorNodelet::onPilotOverride, this),
                    pnh_.advertiseService("inject/mute_odometry", &SimulatorNodelet::onMuteOdometry, this),
                    pnh_.advertiseService("inject/mute_joint_states", &SimulatorNodelet::onMuteJointStates, this)};
    const double scale = config_.time_scale > 0.0 ? config_.time_scale : 1.0;
    timer_ = pnh_.createSteadyTimer(ros::WallDuration(1.0 / (config_.physics_rate_hz * scale)),
                                    &SimulatorNodelet::onTimer, this);
    callbacks_.start();
    if (config_.time_scale > 0.0)
      NODELET_WARN_STREAM(getName() << ": driving /clock at up to " << config_.time_scale
                                    << " x the wall clock (clock/time_scale)");
    NODELET_INFO_STREAM(getName() << ": simulating from [" << config_.sim.initial_position.transpose() << "], yaw "
                                  << config_.sim.initial_yaw << ", joints [" << config_.sim.initial_joints.transpose()
                                  << "]");
  }

  // Setpoint callbacks hand the command to the core at its arrival time (cheap copies).
  void onRaw(const PositionTarget::ConstPtr& m) {
    if (m->coordinate_frame != PositionTarget::FRAME_LOCAL_NED || (m->type_mask & PositionTarget::FORCE)) {
      NODELET_WARN_THROTTLE(2.0, "setpoint_raw: only FRAME_LOCAL_NED with acceleration (no FORCE) is simulated; ignored");
      return;
    }
    MultirotorSetpoint sp;
    const uint16_t mask = m->type_mask;
    sp.use_position = !(mask & (PositionTarget::IGNORE_PX | PositionTarget::IGNORE_PY | PositionTarget::IGNORE_PZ));
    sp.use_velocity = !(mask & (PositionTarget::IGNORE_VX | PositionTarget::IGNORE_VY | PositionTarget::IGNORE_VZ));
    sp.use_acceleration =
        !(mask & (PositionTarget::IGNORE_AFX | PositionTarget::IGNORE_AFY | PositionTarget::IGNORE_AFZ));
    sp.use_yaw = !(mask & PositionTarget::IGNORE_YAW);
    sp.use_yaw_rate = !(mask & PositionTarget::IGNORE_YAW_RATE);
    sp.position = Eigen::Vector3d(m->position.x, m->position.y, m->position.z);
    sp.velocity = Eigen::Vector3d(m->velocity.x, m->velocity.y, m->velocity.z);
    sp.acceleration = Eigen::Vector3d(m->acceleration_or_force.x, m->acceleration_or_force.y, m->acceleration_or_force.z);
    sp.yaw = m->yaw;
    sp.yaw_rate = m->yaw_rate;
    if (!sp.position.allFinite() || !sp.velocity.allFinite() || !sp.acceleration.allFinite()) return;
    sim_->commandMultirotor(sp, now());
    last_setpoint_ = now();
  }

  void onPose(const geometry_msgs::PoseStamped::ConstPtr& m) {
    MultirotorSetpoint sp;  // position + yaw
    sp.position = Eigen::Vector3d(m->pose.position.x, m->pose.position.y, m->pose.position.z);
    const auto& q = m->pose.orientation;
    sp.yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    if (!sp.position.allFinite()) return;
    sim_->commandMultirotor(sp, now());
    last_setpoint_ = now();
  }

  void onJoints(const trajectory_msgs::JointTrajectory::ConstPtr& m) {
    const int n = static_cast<int>(config_.joint_names.size());
    std::vector<int> idx(static_cast<size_t>(n), -1);
    for (std::size_t i = 0; i < m->joint_names.size(); ++i)
      for (int j = 0; j < n; ++j)
        if (m->joint_names[i] == config_.joint_names[static_cast<size_t>(j)]) idx[static_cast<size_t>(j)] = static_cast<int>(i);
    for (int j = 0; j < n; ++j)
      if (idx[static_cast<size_t>(j)] < 0) {
        NODELET_WARN_THROTTLE(2.0, "joint_trajectory without joint %s: ignored", config_.joint_names[static_cast<size_t>(j)].c_str());
        return;
      }
    JointCommand cmd;  // like dynamixel_workbench: timed from arrival, header.stamp ignored
    bool with_vel = true;
    const auto pick = [&](const std::vector<double>& values) {
      JointVector q(n);
      for (int j = 0; j < n; ++j) q(j) = values[static_cast<size_t>(idx[static_cast<size_t>(j)])];
      return q;
    };
    for (const auto& pt : m->points) {
      if (pt.positions.size() != m->joint_names.size()) return;
      cmd.times.push_back(pt.time_from_start.toSec());
      cmd.positions.push_back(pick(pt.positions));
      with_vel = with_vel && pt.velocities.size() == m->joint_names.size();
      if (with_vel) cmd.velocities.push_back(pick(pt.velocities));
    }
    if (!with_vel) cmd.velocities.clear();
    const auto result = sim_->commandJoints(cmd, now());
    if (result == Simulator::JointCommandResult::kMalformed)
      NODELET_WARN_THROTTLE(2.0, "malformed joint_trajectory (times must increase from > 0): ignored");
    else if (result == Simulator::JointCommandResult::kDroppedWhileMoving)
      NODELET_DEBUG_THROTTLE(2.0, "joint_trajectory dropped: the previous one is still running");
  }

  bool onPilotOverride(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    sim_->setPilotOverride(req.data);
    return inject("pilot override", req.data, res);
  }
  bool onMuteOdometry(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    mute_odometry_ = req.data;
    return inject("odometry muted", req.data, res);
  }
  bool onMuteJointStates(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    mute_joint_states_ = req.data;
    return inject("joint states muted", req.data, res);
  }
  bool inject(const std::string& what, bool on, std_srvs::SetBool::Response& res) {
    NODELET_WARN_STREAM(getName() << ": fault injection: " << what << (on ? " on" : " off"));
    res.success = true;
    res.message = what + (on ? " on" : " off");
    return true;
  }

  /// s: simulated time (our own clock with clock/time_scale, else ROS time). One thread: the
  /// callbacks and the timer share this nodelet's own queue.
  double now() const { return config_.time_scale > 0.0 ? clock_now_ : ros::Time::now().toSec(); }

  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(clock_now_);
    clock_pub_.publish(c);
  }

  void onTimer(const ros::SteadyTimerEvent&) {
    if (config_.time_scale > 0.0) {
      const double next = clock_now_ + 1.0 / config_.physics_rate_hz;
      if (last_setpoint_ > 0.0 && next > last_setpoint_ + config_.max_setpoint_lead_s) return;  // wait for the bridge
      clock_now_ = next;
      publishClock();
    }
    const ros::Time now(this->now());
    sim_->advance(now.toSec());
    const SimState& s = sim_->state();
    if (++ticks_ % output_every_ == 0) publishOutputs(s, now);
    if (ticks_ % state_every_ == 0 || s.offboard != last_offboard_) publishState(s, now);
    last_offboard_ = s.offboard;
  }

  void publishOutputs(const SimState& s, const ros::Time& stamp) {
    if (!mute_joint_states_) {
      sensor_msgs::JointState js;
      js.header.stamp = stamp;
      js.name = config_.joint_names;
      js.position.assign(s.joints.data(), s.joints.data() + s.joints.size());
      js.velocity.assign(s.joint_rates.data(), s.joint_rates.data() + s.joint_rates.size());
      joint_pub_.publish(js);
    }
    if (mute_odometry_) return;
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = config_.frame_id;
    odom.child_frame_id = config_.base_frame;
    odom.pose.pose.position.x = s.position.x();
    odom.pose.pose.position.y = s.position.y();
    odom.pose.pose.position.z = s.position.z();
    odom.pose.pose.orientation.x = s.orientation.x();
    odom.pose.pose.orientation.y = s.orientation.y();
    odom.pose.pose.orientation.z = s.orientation.z();
    odom.pose.pose.orientation.w = s.orientation.w();
    const Eigen::Vector3d v_body = s.orientation.conjugate() * s.velocity;  // mavros: twist in the body frame
    odom.twist.twist.linear.x = v_body.x();
    odom.twist.twist.linear.y = v_body.y();
    odom.twist.twist.linear.z = v_body.z();
    odom.twist.twist.angular.x = s.angular_velocity_body.x();
    odom.twist.twist.angular.y = s.angular_velocity_body.y();
    odom.twist.twist.angular.z = s.angular_velocity_body.z();
    odom_pub_.publish(odom);

    geometry_msgs::PoseStamped pose;
    pose.header = odom.header;
    pose.pose = odom.pose.pose;
    pose_pub_.publish(pose);

    // Only the vehicle pose, as mavros does: the arm frames are robot_state_publisher's, from
    // the joint states above and the URDF (am_bringup/launch/robot_description.launch).
    tf_->sendTransform(transform(stamp, config_.frame_id, config_.base_frame, s.position, s.orientation));
  }

  static geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                                   const std::string& child, const Eigen::Vector3d& t,
                                                   const Eigen::Quaterniond& q) {
    geometry_msgs::TransformStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = parent;
    m.child_frame_id = child;
    m.transform.translation.x = t.x();
    m.transform.translation.y = t.y();
    m.transform.translation.z = t.z();
    m.transform.rotation.x = q.x();
    m.transform.rotation.y = q.y();
    m.transform.rotation.z = q.z();
    m.transform.rotation.w = q.w();
    return m;
  }

  void publishState(const SimState& s, const ros::Time& stamp) {
    mavros_wire::State m;
    m.header.stamp = stamp;
    m.connected = 1;
    m.armed = 1;  // the simulated vehicle starts in the air
    m.guided = s.offboard ? 1 : 0;
    m.manual_input = 0;
    m.mode = s.offboard ? mavros_wire::State::MODE_PX4_OFFBOARD : mavros_wire::State::MODE_PX4_LOITER;
    m.system_status = 4;  // MAV_STATE_ACTIVE
    state_pub_.publish(m);
  }

  ros::NodeHandle nh_, pnh_;
  ros_adapter::OwnCallbackThread callbacks_;
  ros_adapter::SimulatorNodeConfig config_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  ros::Publisher odom_pub_, pose_pub_, state_pub_, joint_pub_, clock_pub_;
  double clock_now_{0.0};  ///< s, simulated time when driving /clock
  double last_setpoint_{0.0};  ///< s, arrival of the latest multirotor setpoint (0: none yet)
  ros::Subscriber raw_sub_, pos_sub_, joint_sub_;
  std::vector<ros::ServiceServer> inject_srvs_;
  bool mute_odometry_{false}, mute_joint_states_{false};  ///< fault injection (own thread only)
  ros::SteadyTimer timer_;
  int output_every_{2}, state_every_{20};
  long ticks_{0};
  bool last_offboard_{false};
};

}  // namespace am_planning

PLUGINLIB_EXPORT_CLASS(am_planning::SimulatorNodelet, nodelet::Nodelet)
