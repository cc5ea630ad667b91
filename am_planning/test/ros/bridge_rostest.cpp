// Client of test/bridge.test (bridge + simulator in one manager). Checks, in order:
//  1. before any trajectory the bridge streams a hold setpoint at the simulator's pose,
//     and the simulator reports OFFBOARD on /mavros/state;
//  2. while every core of the machine is kept busy, setpoints arrive at >= min_rate_hz
//     (counted by their stamps over a window) and the arm gets short 2-point trajectories;
//  3. the simulated robot follows a published trajectory and ends within a few cm of its end;
//  4. after the end the bridge holds the final point (zero velocity);
//  5. the PositionTarget on the wire has the official type name and MD5;
//  6. when the odometry stops (the simulator is unloaded) the bridge reports stale odometry
//     and keeps streaming a hold setpoint at full rate.
// Every wait is a condition with a timeout.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <am_msgs/CoupledTrajectory.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "am_planning/model/robot_model.h"
#include "bridge_client.h"

namespace {

using namespace bridge_test;

Recorder* rec = nullptr;
tf2_ros::Buffer* tf_buffer = nullptr;
ros::Publisher traj_pub;

std::string status() { return bridge_test::status(rec); }
std::vector<PositionTarget> setpointsIn(double a, double b) { return bridge_test::setpointsIn(rec, a, b); }

// The demo trajectory: rest to rest over T along a straight line, yaw and joints rest to rest;
// the yaw (0.25 rad, 0.094 rad/s at most: inside the bridge's 0.1 rad/s) makes body and map
// twists differ.
const double kT = 4.0;
const double kP0[3] = {-1.0, 0.0, 0.6}, kP1[3] = {-0.2, 0.3, 0.9};
const double kYaw1 = 0.25;
const double kQ0[2] = {0.6, -0.9}, kQ1[2] = {0.9, -0.6};

Move demoMove() {
  Move m;
  m.T = kT;
  m.p0 = Eigen::Vector3d(kP0[0], kP0[1], kP0[2]);
  m.p1 = Eigen::Vector3d(kP1[0], kP1[1], kP1[2]);
  m.yaw1 = kYaw1;
  m.q0 = Eigen::Vector2d(kQ0[0], kQ0[1]);
  m.q1 = Eigen::Vector2d(kQ1[0], kQ1[1]);
  return m;
}

am_msgs::CoupledTrajectory demoTrajectory(const ros::Time& start, uint32_t id) { return demoMove().msg(start, id); }

double refPosition(int d, double tau) { return demoMove().position(tau)(d); }

/// Busy threads on every core (plus one) until stopped.
class CpuLoad {
 public:
  explicit CpuLoad(unsigned n) {
    for (unsigned i = 0; i < n; ++i)
      threads_.emplace_back([this] {
        volatile double x = 1.0;
        while (!stop_) x = std::sqrt(x * x + 1.0) - 0.5;
      });
  }
  ~CpuLoad() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

double min_rate_hz = 45.0, window_s = 3.0;

}  // namespace

TEST(Bridge, HoldsBeforeTheFirstTrajectoryAndTheSimulatorIsOffboard) {
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: no trajectory yet"); }, 20.0)) << status();
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->has_state && rec->state.mode == "OFFBOARD" && rec->state.connected && rec->state.armed;
  }, 10.0));
  const double now = ros::Time::now().toSec();
  const auto sps = setpointsIn(now, now + 1.0);
  ASSERT_GE(sps.size(), 40u);
  for (const auto& s : sps) {
    EXPECT_NEAR(s.position.x, kP0[0], 0.02);
    EXPECT_NEAR(s.position.y, kP0[1], 0.02);
    EXPECT_NEAR(s.position.z, kP0[2], 0.02);
    EXPECT_DOUBLE_EQ(s.velocity.x, 0.0);
    EXPECT_DOUBLE_EQ(s.acceleration_or_force.z, 0.0);
    EXPECT_EQ(s.coordinate_frame, PositionTarget::FRAME_LOCAL_NED);
    EXPECT_EQ(s.type_mask, 0u);  // position + velocity + acceleration + yaw + yaw rate
  }
  std::lock_guard<std::mutex> l(rec->m);
  ASSERT_FALSE(rec->arm.empty());
  EXPECT_EQ(rec->arm.back().points.size(), 2u);
  EXPECT_NEAR(rec->arm.back().points[0].positions[0], kQ0[0], 0.02);
}

namespace {

/// The setpoints stamped in a window [a, b] while every core is kept busy, and the arm
/// trajectories sent meanwhile (since `arm_before` of them).
struct LoadWindow {
  std::vector<PositionTarget> setpoints;
  double a, b;
  std::size_t arm_count;
};

LoadWindow setpointsUnderLoad(std::size_t arm_before) {
  LoadWindow w;
  CpuLoad load(std::thread::hardware_concurrency() + 1);
  w.a = ros::Time::now().toSec() + 0.2;
  w.b = w.a + window_s;
  w.setpoints = setpointsIn(w.a, w.b);
  std::lock_guard<std::mutex> l(rec->m);
  w.arm_count = rec->arm.size() - arm_before;
  return w;
}

/// Full rate for the setpoints and the arm, and the setpoints are the trajectory started at `start`.
void expectFullRateOnTheTrajectory(const LoadWindow& w, const ros::Time& start) {
  const double rate = w.setpoints.size() / window_s;
  testing::Test::RecordProperty("setpoint_rate_under_load_hz", std::to_string(rate));
  std::printf("setpoint rate under load: %.1f Hz (%zu in %.1f s), %zu arm trajectories\n", rate, w.setpoints.size(),
              window_s, w.arm_count);
  EXPECT_GE(rate, min_rate_hz);
  EXPECT_GE(w.arm_count / (w.b - w.a + 0.5), min_rate_hz * 0.8);
  // The setpoints are the trajectory: compare with the reference at their stamps.
  for (const auto& s : w.setpoints) {
    const double tau = s.header.stamp.toSec() - start.toSec();
    EXPECT_NEAR(s.position.x, refPosition(0, tau), 1e-6);
    EXPECT_NEAR(s.position.z, refPosition(2, tau), 1e-6);
  }
}

/// After the end of the trajectory started at `start`: the simulated robot arrives within a
/// few cm, the arm at its goal, and the bridge holds the final point.
void expectArrivalAndHold(const ros::Time& start) {
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: trajectory of plan 42 finished"); }, kT + 5.0))
      << status();
  const double t_end = start.toSec() + kT;
  const bool arrived = waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    if (rec->odom.empty() || rec->joints.position.size() != 2) return false;
    const Stamped3& o = rec->odom.back();
    return std::hypot(o.x - kP1[0], o.y - kP1[1], o.z - kP1[2]) < 0.03 &&
           std::abs(rec->joints.position[0] - kQ1[0]) < 0.02 && std::abs(rec->joints.position[1] - kQ1[1]) < 0.02;
  }, 5.0);
  {
    std::lock_guard<std::mutex> l(rec->m);
    ASSERT_FALSE(rec->odom.empty());
    const Stamped3& o = rec->odom.back();
    std::printf("final position error %.3f m at %.2f s after the end\n",
                std::hypot(o.x - kP1[0], o.y - kP1[1], o.z - kP1[2]), o.t - t_end);
  }
  EXPECT_TRUE(arrived);
  const double now = ros::Time::now().toSec();
  for (const auto& s : setpointsIn(now, now + 0.5)) {
    EXPECT_NEAR(s.position.x, kP1[0], 1e-6);
    EXPECT_NEAR(s.position.y, kP1[1], 1e-6);
    EXPECT_NEAR(s.position.z, kP1[2], 1e-6);
    EXPECT_NEAR(s.yaw, kYaw1, 1e-5);
    EXPECT_DOUBLE_EQ(s.velocity.x, 0.0);
    EXPECT_DOUBLE_EQ(s.yaw_rate, 0.0);
  }
}

/// The end-effector frame on TF is the forward kinematics of odometry + joint states.
void expectEndEffectorOnTf() {
  geometry_msgs::TransformStamped ee;
  ASSERT_NO_THROW(ee = tf_buffer->lookupTransform("map", "end_effector", ros::Time(0), ros::Duration(2.0)));
  std::lock_guard<std::mutex> l(rec->m);
  const Stamped3& o = rec->odom.back();
  am_planning::PitchPitchArm arm;  // config/robot.yaml holds the same (REFERENCE.md) values
  ros::param::get("/simulator/robot/shoulder_offset", arm.shoulder_offset);
  ros::param::get("/simulator/robot/link1_length", arm.link1_length);
  ros::param::get("/simulator/robot/link2_length", arm.link2_length);
  am_planning::RobotConfig robot;
  robot.arm = am_planning::pitchPitchChain(arm);
  const Eigen::Vector2d theta(rec->joints.position[0], rec->joints.position[1]);
  const Eigen::Vector3d expected =
      Eigen::Vector3d(o.x, o.y, o.z) + o.q * am_planning::armForwardKinematics(robot, theta).endEffector();
  EXPECT_NEAR(ee.transform.translation.x, expected.x(), 0.01);
  EXPECT_NEAR(ee.transform.translation.y, expected.y(), 0.01);
  EXPECT_NEAR(ee.transform.translation.z, expected.z(), 0.01);
}

/// The odometry twist is in the body frame (as mavros publishes it): rotated into map it
/// matches the velocity seen in the positions.
void expectBodyTwistMatchesPositions(const std::vector<Stamped3>& odom, const ros::Time& start) {
  int checked = 0;
  for (std::size_t i = 5; i + 5 < odom.size(); i += 10) {
    const Stamped3 &a = odom[i - 5], &o = odom[i], &b = odom[i + 5];
    const double tau = o.t - start.toSec();
    if (tau < 1.0 || tau > kT - 1.0 || b.t - a.t < 1e-3) continue;
    const Eigen::Vector3d fd = (Eigen::Vector3d(b.x, b.y, b.z) - Eigen::Vector3d(a.x, a.y, a.z)) / (b.t - a.t);
    EXPECT_LT((o.q * o.v_body - fd).norm(), 0.05) << "at tau = " << tau;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

/// Tracking lag: the delay (0 to 0.6 s) that best aligns the odometry with the reference.
double trackingLag(const std::vector<Stamped3>& odom, const ros::Time& start) {
  double best_delay = 0.0, best = 1e18;
  for (double d = 0.0; d <= 0.6; d += 0.01) {
    double e = 0.0;
    int n = 0;
    for (const auto& o : odom) {
      const double tau = o.t - start.toSec();
      if (tau < 0.0 || tau > kT) continue;
      e += std::pow(o.x - refPosition(0, tau - d), 2) + std::pow(o.z - refPosition(2, tau - d), 2);
      ++n;
    }
    if (n > 0 && e < best) best = e, best_delay = d;
  }
  return best_delay;
}

}  // namespace

TEST(Bridge, StreamsAtFullRateUnderLoadAndTheRobotFollows) {
  const ros::Time start = ros::Time::now() + ros::Duration(0.3);
  std::size_t arm_before;
  {
    std::lock_guard<std::mutex> l(rec->m);
    arm_before = rec->arm.size();
    rec->odom.clear();
  }
  traj_pub.publish(demoTrajectory(start, 42));
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "tracking plan 42"); }, 5.0)) << status();

  expectFullRateOnTheTrajectory(setpointsUnderLoad(arm_before), start);
  // The end: hold at the final point.
  ASSERT_NO_FATAL_FAILURE(expectArrivalAndHold(start));
  ASSERT_NO_FATAL_FAILURE(expectEndEffectorOnTf());

  std::lock_guard<std::mutex> l(rec->m);
  expectBodyTwistMatchesPositions(rec->odom, start);
  const double best_delay = trackingLag(rec->odom, start);
  RecordProperty("tracking_lag_s", std::to_string(best_delay));
  std::printf("tracking lag %.2f s\n", best_delay);
  EXPECT_LE(best_delay, 0.4);
}

TEST(Bridge, PositionTargetOnTheWireIsTheOfficialType) {
  std::lock_guard<std::mutex> l(rec->m);
  // The MD5 of mavros_msgs/PositionTarget computed from its official definition
  // (see test/ros/mavros_md5_msgtest.cpp, which recomputes it from the .msg text).
  EXPECT_EQ(rec->wire_md5, "dedb0081aaf8cb20209737746bb49117");
  EXPECT_EQ(rec->wire_type, "mavros_msgs/PositionTarget");
}

TEST(Bridge, StaleOdometryHoldsAndKeepsStreaming) {
  nodelet::NodeletUnload srv;
  srv.request.name = "/simulator";
  ASSERT_TRUE(ros::service::waitForService("/bridge_test_manager/unload_nodelet", ros::Duration(5.0)));
  ASSERT_TRUE(ros::service::call("/bridge_test_manager/unload_nodelet", srv));
  ASSERT_TRUE(srv.response.success);
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: odometry stale"); }, 5.0)) << status();
  const double now = ros::Time::now().toSec();
  const auto sps = setpointsIn(now, now + 1.0);
  EXPECT_GE(sps.size() / 1.0, min_rate_hz);
  for (const auto& s : sps) {  // still the hold at the end of the last trajectory
    EXPECT_NEAR(s.position.x, kP1[0], 1e-6);
    EXPECT_NEAR(s.position.z, kP1[2], 1e-6);
    EXPECT_DOUBLE_EQ(s.velocity.x, 0.0);
  }
  // A trajectory offered now is refused.
  traj_pub.publish(demoTrajectory(ros::Time::now() + ros::Duration(0.2), 43));
  ASSERT_TRUE(waitFor([] { return status().find("plan 43 refused") != std::string::npos; }, 5.0)) << status();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bridge_rostest");
  ros::NodeHandle nh, pnh("~");
  pnh.param("min_rate_hz", min_rate_hz, min_rate_hz);
  pnh.param("window_s", window_s, window_s);
  Recorder r;
  rec = &r;
  const auto subscriptions = subscribeAll(nh, &r);
  traj_pub = nh.advertise<am_msgs::CoupledTrajectory>("/planning/trajectory", 1, true);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  tf_buffer = &buffer;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
