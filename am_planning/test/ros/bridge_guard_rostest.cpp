// Client of test/bridge_guard.test (bridge + simulator, the shipped bridge.yaml, the S1 map's
// geofence). The bridge's own safety envelope, independent of any planner: four crafted
// trajectories, each starting exactly where the robot hovers (outside the geofence, too fast,
// a NaN coefficient, a joint beyond its limit), are refused whole with the reason on ~status
// and counted on ~refused_count, and are not flown: the simulator's odometry and joint states
// stay at the hover pose over the time each would have moved it. A valid trajectory sent
// right after is flown to its end. Every wait is a condition with a timeout.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>

#include <limits>

#include "bridge_client.h"

using namespace bridge_test;

namespace {

Recorder* rec = nullptr;
ros::Publisher traj_pub;
std::mutex count_mutex;
uint32_t refused_count = 0;

std::string status() { return bridge_test::status(rec); }

void onRefusedCount(const std_msgs::UInt32::ConstPtr& m) {
  std::lock_guard<std::mutex> l(count_mutex);
  refused_count = m->data;
}

uint32_t refusedCount() {
  std::lock_guard<std::mutex> l(count_mutex);
  return refused_count;
}

/// The hover pose of the simulator at the start (its configured initial state: S1's start).
const Eigen::Vector3d kHover(-1.0, 0.0, 0.6);
const Eigen::Vector2d kJoints(0.6, -0.9);

Move hoverMove(double T) {
  Move m;
  m.T = T;
  m.p0 = m.p1 = kHover;
  m.q0 = m.q1 = kJoints;
  return m;
}

/// Odometry and joint states received with stamps in [a, b] (waits until both reach b).
void expectStillOver(double a, double b, const std::string& what) {
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(rec->m);
    return !rec->odom.empty() && rec->odom.back().t > b && !rec->joint_history.empty() &&
           rec->joint_history.back().first > b;
  }, b - ros::Time::now().toSec() + 10.0)) << what << ": no odometry / joint states up to " << b;
  std::lock_guard<std::mutex> l(rec->m);
  int n = 0;
  double worst = 0.0, worst_q = 0.0;
  for (const auto& o : rec->odom)
    if (o.t >= a && o.t <= b) {
      worst = std::max(worst, (Eigen::Vector3d(o.x, o.y, o.z) - kHover).norm());
      ++n;
    }
  for (const auto& j : rec->joint_history)
    if (j.first >= a && j.first <= b) worst_q = std::max(worst_q, (j.second - kJoints).cwiseAbs().maxCoeff());
  EXPECT_GT(n, 20) << what;
  EXPECT_LT(worst, 0.03) << what << ": the robot moved " << worst << " m";
  EXPECT_LT(worst_q, 0.01) << what << ": a joint moved " << worst_q << " rad";
  std::printf("%s: not flown (largest deviation %.4f m, %.4f rad over %.1f s)\n", what.c_str(), worst, worst_q, b - a);
}

/// Publishes `m` (starting 0.3 s from now), waits for its refusal naming `reason_part`, and
/// checks the robot does not move over the time the trajectory would have moved it.
void expectRefusedAndNotFlown(am_msgs::CoupledTrajectory m, const std::string& reason_part, const std::string& what,
                              double watch_s) {
  const uint32_t before = refusedCount();
  const ros::Time start = ros::Time::now() + ros::Duration(0.3);
  m.header.stamp = start;
  traj_pub.publish(m);
  const std::string tag = "plan " + std::to_string(m.plan_id) + " refused";
  ASSERT_TRUE(waitFor([&] { return status().find(tag) != std::string::npos; }, 5.0)) << what << ": " << status();
  const std::string s = status();
  EXPECT_NE(s.find(reason_part), std::string::npos) << what << ": " << s;
  EXPECT_EQ(s.rfind("hold:", 0), 0u) << what << ": " << s;
  std::printf("%s -> %s\n", what.c_str(), s.c_str());
  EXPECT_TRUE(waitFor([&] { return refusedCount() == before + 1; }, 5.0)) << what;
  expectStillOver(start.toSec(), start.toSec() + watch_s, what);
}

}  // namespace

TEST(BridgeGuard, HoversAtTheStart) {
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: no trajectory yet"); }, 20.0)) << status();
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->has_state && rec->state.mode == "OFFBOARD" && !rec->odom.empty() && !rec->joint_history.empty();
  }, 10.0));
  EXPECT_EQ(refusedCount(), 0u);
}

TEST(BridgeGuard, OutsideTheGeofenceIsNotFlown) {
  Move m = hoverMove(20.0);  // climbs 3 m slowly: z reaches 3.6 > the S1 map's 3.0
  m.p1.z() += 3.0;
  expectRefusedAndNotFlown(m.msg(ros::Time(0), 101), "leaves the geofence", "outside the geofence", 3.0);
}

TEST(BridgeGuard, TooFastIsNotFlown) {
  Move m = hoverMove(8.0);  // 8 m in 8 s: 1.875 m/s at the middle (limit 1.5), 0.72 m/s^2
  m.p1.x() += 8.0;
  expectRefusedAndNotFlown(m.msg(ros::Time(0), 102), "velocity x", "too fast", 3.0);
}

TEST(BridgeGuard, ANaNCoefficientIsNotFlown) {
  Move m = hoverMove(4.0);
  m.p1.y() += 0.5;
  am_msgs::CoupledTrajectory msg = m.msg(ros::Time(0), 103);
  msg.position_coeffs[9] = std::numeric_limits<double>::quiet_NaN();  // y, tau^3
  expectRefusedAndNotFlown(msg, "not finite", "a NaN coefficient", 3.0);
}

TEST(BridgeGuard, AJointBeyondItsLimitIsNotFlown) {
  Move m = hoverMove(10.0);  // joint 1 from 0.6 to 0.1 rad at 0.075 rad/s; its limit is 0.4
  m.q1(0) = 0.1;
  expectRefusedAndNotFlown(m.msg(ros::Time(0), 104), "joint 1", "a joint beyond its limit", 4.0);
}

TEST(BridgeGuard, AValidTrajectoryRightAfterIsFlown) {
  Move m = hoverMove(4.0);
  m.p1 += Eigen::Vector3d(0.6, 0.3, 0.3);
  m.yaw1 = 0.2;
  m.q1 = Eigen::Vector2d(0.8, -0.7);
  const ros::Time start = ros::Time::now() + ros::Duration(0.3);
  traj_pub.publish(m.msg(start, 105));
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "tracking plan 105"); }, 5.0)) << status();
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: trajectory of plan 105 finished"); }, m.T + 5.0))
      << status();
  const bool arrived = waitFor([&] {
    std::lock_guard<std::mutex> l(rec->m);
    if (rec->odom.empty() || rec->joint_history.empty()) return false;
    const Stamped3& o = rec->odom.back();
    return (Eigen::Vector3d(o.x, o.y, o.z) - m.p1).norm() < 0.03 &&
           (rec->joint_history.back().second - m.q1).cwiseAbs().maxCoeff() < 0.02;
  }, 5.0);
  EXPECT_TRUE(arrived);
  EXPECT_EQ(refusedCount(), 4u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bridge_guard_rostest");
  ros::NodeHandle nh;
  Recorder r;
  rec = &r;
  const auto subscriptions = subscribeAll(nh, &r);
  auto count_sub = nh.subscribe("/bridge/refused_count", 10, &onRefusedCount);
  traj_pub = nh.advertise<am_msgs::CoupledTrajectory>("/planning/trajectory", 10, true);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
