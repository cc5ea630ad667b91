// Client of test/bridge_faults.test (the headless S1 stack): faults injected mid-flight
// through the simulator's ~inject/* services, and a goal flood. Each asserts no unsafe
// setpoint (all finite, none moving further from the previous one than 1.05 v_max over the
// period + 3 cm, except while the FCU is not taking them) and a clear status:
//  1. odometry stops: the bridge holds at the reference (not the stale odometry), says so,
//     and resumes only on a new trajectory;
//  2. joint states stop: body and arm hold, planning answers NO_STATE;
//  3. the FCU leaves OFFBOARD and returns: trajectory abandoned, hold follows the odometry,
//     new trajectories refused meanwhile; back in OFFBOARD it holds where the vehicle is;
//  4. 50 goals/s for 10 s on ~ee_goal: every goal gets exactly one result (goals beyond the
//     bounded queue: "too many goals queued"), the bridge streams at >= 45 Hz.
// Every wait is a condition with a timeout.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include <am_msgs/PlanResult.h>
#include <am_msgs/PlanToEePose.h>
#include <geometry_msgs/PoseStamped.h>

#include <map>

#include "bridge_client.h"

using namespace bridge_test;

namespace {

Recorder* rec = nullptr;
ros::Publisher traj_pub, goal_pub;
std::mutex results_mutex;
std::vector<am_msgs::PlanResult> results;
/// Intervals (stamps) in which the FCU did not take the setpoints: no step check there.
std::vector<std::pair<double, double>> pilot_intervals;
uint32_t next_plan_id = 200;

void onResult(const am_msgs::PlanResult::ConstPtr& r) {
  std::lock_guard<std::mutex> l(results_mutex);
  results.push_back(*r);
}

std::string status() { return bridge_test::status(rec); }

bool inject(const std::string& what, bool on) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  return ros::service::call("/simulator/inject/" + what, srv) && srv.response.success;
}

Eigen::Vector3d lastSetpoint() {
  std::lock_guard<std::mutex> l(rec->m);
  const auto& p = rec->setpoints.back().position;
  return {p.x, p.y, p.z};
}

Eigen::Vector3d lastOdometry() {
  std::lock_guard<std::mutex> l(rec->m);
  const Stamped3& o = rec->odom.back();
  return {o.x, o.y, o.z};
}

Eigen::Vector2d lastJoints() {
  std::lock_guard<std::mutex> l(rec->m);
  return rec->joint_history.back().second;
}

std::size_t statusCount() {
  std::lock_guard<std::mutex> l(rec->m);
  return rec->statuses.size();
}

/// A move from where the bridge commands now (position and joints) by `dp` / `dq` over T.
Move moveFromHere(const Eigen::Vector3d& dp, const Eigen::Vector2d& dq, double T) {
  Move m;
  m.T = T;
  m.p0 = lastSetpoint();
  m.p1 = m.p0 + dp;
  {
    std::lock_guard<std::mutex> l(rec->m);
    m.yaw0 = m.yaw1 = rec->setpoints.back().yaw;
    const auto& a = rec->arm.back().points.front().positions;
    m.q0 = Eigen::Vector2d(a[0], a[1]);
  }
  m.q1 = m.q0 + dq;
  return m;
}

/// Publishes `m` to start 0.3 s from now; waits until it is tracked. Returns its start.
ros::Time fly(const Move& m, uint32_t id) {
  const ros::Time start = ros::Time::now() + ros::Duration(0.3);
  traj_pub.publish(m.msg(start, id));
  EXPECT_TRUE(waitFor([&] { return startsWith(status(), "tracking plan " + std::to_string(id)); }, 5.0)) << status();
  return start;
}

void flyToTheEnd(const Move& m, uint32_t id) {
  fly(m, id);
  ASSERT_TRUE(waitFor([&] { return startsWith(status(), "hold: trajectory of plan " + std::to_string(id) + " finished"); },
                      m.T + 5.0))
      << status();
  EXPECT_TRUE(waitFor([&] { return (lastOdometry() - m.p1).norm() < 0.03; }, 5.0))
      << "the robot did not arrive: " << (lastOdometry() - m.p1).norm() << " m off";
}

/// Every setpoint received so far is finite, and none moved further from the previous one
/// than 1.05 v_max over the stamps' difference + 3 cm (a plan from the measured state may take
/// over a few mm off the hold), outside the pilot intervals.
void expectNoUnsafeSetpoint() {
  std::lock_guard<std::mutex> l(rec->m);
  const Eigen::Vector3d v_max(1.5, 1.5, 1.5);
  int checked = 0;
  for (std::size_t i = 1; i < rec->setpoints.size(); ++i) {
    const PositionTarget &a = rec->setpoints[i - 1], &b = rec->setpoints[i];
    const double ta = a.header.stamp.toSec(), tb = b.header.stamp.toSec();
    const Eigen::Vector3d pa(a.position.x, a.position.y, a.position.z), pb(b.position.x, b.position.y, b.position.z);
    ASSERT_TRUE(pb.allFinite() && std::isfinite(b.yaw) && std::isfinite(b.velocity.x)) << "at " << tb;
    bool pilot = false;
    for (const auto& iv : pilot_intervals) pilot = pilot || (tb >= iv.first && ta <= iv.second);
    if (pilot) continue;
    for (int k = 0; k < 3; ++k)
      ASSERT_LE(std::abs(pb(k) - pa(k)), 1.05 * v_max(k) * (tb - ta) + 0.03) << "setpoint jump at " << tb;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace

TEST(BridgeFaults, StackUp) {
  ASSERT_TRUE(waitFor([] { return startsWith(status(), "hold: no trajectory yet"); }, 60.0)) << status();
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->has_state && rec->state.mode == "OFFBOARD" && !rec->odom.empty() && !rec->joint_history.empty() &&
           !rec->arm.empty() && !rec->setpoints.empty();
  }, 20.0));
  ASSERT_TRUE(ros::service::waitForService("/simulator/inject/mute_odometry", ros::Duration(10.0)));
}

TEST(BridgeFaults, OdometryStopsMidFlight) {
  const Move m = moveFromHere({-0.6, 0.4, 0.3}, {0.0, 0.0}, 6.0);
  const uint32_t id = ++next_plan_id;
  const ros::Time start = fly(m, id);
  ASSERT_TRUE(waitFor([&] { return (ros::Time::now() - start).toSec() > 2.0; }, 10.0));
  ASSERT_TRUE(inject("mute_odometry", true));
  const std::string tag = "plan " + std::to_string(id) + " abandoned";
  ASSERT_TRUE(waitFor([&] { return startsWith(status(), "hold: odometry stale") && status().find(tag) != std::string::npos; },
                      5.0))
      << status();
  // Held at the reference where the trajectory was abandoned: every setpoint since the
  // status changed is the same point, at rest, on the reference path (not the lagging odometry).
  const double t0 = ros::Time::now().toSec();
  const auto held = setpointsIn(rec, t0, t0 + 1.0);
  ASSERT_GT(held.size(), 40u);
  const Eigen::Vector3d h(held.front().position.x, held.front().position.y, held.front().position.z);
  for (const auto& s : held) {
    EXPECT_NEAR(s.position.x, h.x(), 1e-9);
    EXPECT_NEAR(s.position.z, h.z(), 1e-9);
    EXPECT_DOUBLE_EQ(s.velocity.x, 0.0);
  }
  double best = 1e9;  // distance of the hold to the reference path
  for (double tau = 0.0; tau <= m.T; tau += 0.005) best = std::min(best, (m.position(tau) - h).norm());
  EXPECT_LT(best, 1e-3) << "the hold is not on the reference path";
  const Eigen::Vector3d stale = lastOdometry();
  std::printf("odometry stopped: hold %.3f m from the last odometry, %.4f m from the reference path\n",
              (stale - h).norm(), best);
  // A trajectory offered meanwhile is refused.
  traj_pub.publish(moveFromHere({0.1, 0, 0}, {0, 0}, 2.0).msg(ros::Time::now() + ros::Duration(0.3), ++next_plan_id));
  EXPECT_TRUE(waitFor([&] { return status().find("plan " + std::to_string(next_plan_id) + " refused") != std::string::npos; },
                      5.0))
      << status();
  // The odometry returns: still holding (no resume) over several status messages.
  ASSERT_TRUE(inject("mute_odometry", false));
  const std::size_t n = statusCount();
  ASSERT_TRUE(waitFor([&] { return statusCount() >= n + 3; }, 10.0));
  EXPECT_TRUE(startsWith(status(), "hold:")) << status();
  EXPECT_NEAR((lastSetpoint() - h).norm(), 0.0, 1e-9);
  // ... until a new trajectory, which is flown.
  flyToTheEnd(moveFromHere(m.p0 - lastSetpoint(), {0, 0}, 6.0), ++next_plan_id);
  expectNoUnsafeSetpoint();
}

TEST(BridgeFaults, JointStatesStopMidFlight) {
  const Move m = moveFromHere({0.0, -0.3, 0.2}, {0.3, 0.3}, 6.0);
  const uint32_t id = ++next_plan_id;
  const ros::Time start = fly(m, id);
  ASSERT_TRUE(waitFor([&] { return (ros::Time::now() - start).toSec() > 2.0; }, 10.0));
  ASSERT_TRUE(inject("mute_joint_states", true));
  ASSERT_TRUE(waitFor([&] {
    return startsWith(status(), "hold: joint states stale") &&
           status().find("plan " + std::to_string(id) + " abandoned") != std::string::npos;
  }, 5.0)) << status();
  // The arm holds: every streamed joint trajectory since then commands one still pose.
  std::size_t arm_before;
  {
    std::lock_guard<std::mutex> l(rec->m);
    arm_before = rec->arm.size();
  }
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->arm.size() > arm_before + 40;
  }, 5.0));
  {
    std::lock_guard<std::mutex> l(rec->m);
    const auto q = rec->arm[arm_before].points.front().positions;
    for (std::size_t i = arm_before; i < rec->arm.size(); ++i)
      for (const auto& pt : rec->arm[i].points) {
        EXPECT_NEAR(pt.positions[0], q[0], 1e-9);
        EXPECT_NEAR(pt.positions[1], q[1], 1e-9);
        EXPECT_DOUBLE_EQ(pt.velocities[0], 0.0);
      }
  }
  // Planning refuses new goals: NO_STATE.
  am_msgs::PlanToEePose srv;
  srv.request.goal.header.frame_id = "map";
  srv.request.goal.position.x = -1.2;
  srv.request.goal.position.y = 0.3;
  srv.request.goal.position.z = 0.5;
  srv.request.execute = false;
  ASSERT_TRUE(ros::service::call("/planning/plan_to_ee_pose", srv));
  EXPECT_EQ(srv.response.result.status, am_msgs::PlanResult::NO_STATE) << srv.response.result.reason;
  std::printf("joint states stopped: status '%s'; planning: %s\n", status().c_str(),
              srv.response.result.reason.c_str());
  ASSERT_TRUE(inject("mute_joint_states", false));
  const std::size_t n = statusCount();
  ASSERT_TRUE(waitFor([&] { return statusCount() >= n + 3; }, 10.0));
  EXPECT_TRUE(startsWith(status(), "hold:")) << status();
  flyToTheEnd(moveFromHere(m.p0 - lastSetpoint(), m.q0 - lastJoints(), 6.0), ++next_plan_id);
  expectNoUnsafeSetpoint();
}

TEST(BridgeFaults, FcuLeavesOffboardAndReturns) {
  const Move m = moveFromHere({0.4, 0.3, -0.2}, {0.0, 0.0}, 6.0);
  const uint32_t id = ++next_plan_id;
  const ros::Time start = fly(m, id);
  ASSERT_TRUE(waitFor([&] { return (ros::Time::now() - start).toSec() > 2.0; }, 10.0));
  const double t_off = ros::Time::now().toSec();
  ASSERT_TRUE(inject("pilot_override", true));
  ASSERT_TRUE(waitFor([&] {
    return startsWith(status(), "hold: FCU not in OFFBOARD, following the odometry") &&
           status().find("plan " + std::to_string(id) + " abandoned") != std::string::npos;
  }, 5.0)) << status();
  {
    std::lock_guard<std::mutex> l(rec->m);
    EXPECT_NE(rec->state.mode, "OFFBOARD");
  }
  // The hold follows the vehicle (the simulated pilot holds it where it was).
  ASSERT_TRUE(waitFor([&] { return (lastSetpoint() - lastOdometry()).norm() < 0.02; }, 5.0))
      << (lastSetpoint() - lastOdometry()).norm();
  traj_pub.publish(moveFromHere({0.1, 0, 0}, {0, 0}, 2.0).msg(ros::Time::now() + ros::Duration(0.3), ++next_plan_id));
  EXPECT_TRUE(waitFor([&] { return status().find("refused: FCU not in OFFBOARD") != std::string::npos; }, 5.0))
      << status();
  // Back to OFFBOARD: the bridge holds where the vehicle is, the vehicle does not jump.
  ASSERT_TRUE(inject("pilot_override", false));
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->state.mode == "OFFBOARD";
  }, 5.0));
  const double t_on = ros::Time::now().toSec();
  pilot_intervals.push_back({t_off, t_on});
  const Eigen::Vector3d at_return = lastOdometry();
  const auto after = setpointsIn(rec, t_on + 0.1, t_on + 1.5);
  ASSERT_GT(after.size(), 50u);
  for (const auto& s : after)
    EXPECT_LT((Eigen::Vector3d(s.position.x, s.position.y, s.position.z) - at_return).norm(), 0.03);
  EXPECT_LT((lastOdometry() - at_return).norm(), 0.03);
  EXPECT_TRUE(startsWith(status(), "hold:")) << status();
  flyToTheEnd(moveFromHere(m.p0 - lastSetpoint(), {0, 0}, 6.0), ++next_plan_id);
  expectNoUnsafeSetpoint();
}

TEST(BridgeFaults, GoalFloodGetsOneResultEachAndTheBridgeKeepsItsRate) {
  std::size_t before;
  {
    std::lock_guard<std::mutex> l(results_mutex);
    before = results.size();
  }
  const int kGoals = 500;  // 50 per second for 10 s
  const double a = ros::Time::now().toSec();
  ros::Rate rate(50.0);
  for (int i = 0; i < kGoals; ++i) {
    geometry_msgs::PoseStamped g;
    g.header.frame_id = "map";
    g.pose.position.x = -1.2 + 0.002 * (i % 50);  // reachable without crossing the wall
    g.pose.position.y = 0.2;
    g.pose.position.z = 0.5;
    g.pose.orientation.w = 1.0;
    goal_pub.publish(g);
    rate.sleep();
  }
  const double b = ros::Time::now().toSec();
  const bool all = waitFor([&] {
    std::lock_guard<std::mutex> l(results_mutex);
    return results.size() >= before + kGoals;
  }, 60.0);
  std::lock_guard<std::mutex> l(results_mutex);
  EXPECT_TRUE(all) << results.size() - before << " results for " << kGoals << " goals";
  std::map<uint32_t, int> per_goal;
  int dropped = 0, planned = 0;
  for (std::size_t i = before; i < results.size(); ++i) {
    ++per_goal[results[i].goal_id];
    if (results[i].reason.find("too many goals queued") != std::string::npos) ++dropped;
    if (results[i].status == am_msgs::PlanResult::SUCCESS) ++planned;
  }
  EXPECT_EQ(per_goal.size(), static_cast<std::size_t>(kGoals));
  for (const auto& g : per_goal) EXPECT_EQ(g.second, 1) << "goal " << g.first;
  const auto window = setpointsIn(rec, a, b);
  const double hz = window.size() / (b - a);
  std::printf("goal flood: %d goals in %.1f s, %d planned, %d dropped (queue full), bridge at %.1f Hz\n", kGoals,
              b - a, planned, dropped, hz);
  RecordProperty("flood_bridge_rate_hz", std::to_string(hz));
  EXPECT_GE(hz, 45.0);
  expectNoUnsafeSetpoint();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bridge_faults_rostest");
  ros::NodeHandle nh;
  Recorder r;
  rec = &r;
  const auto subscriptions = subscribeAll(nh, &r);
  auto result_sub = nh.subscribe("/planning/result", 1000, &onResult);
  traj_pub = nh.advertise<am_msgs::CoupledTrajectory>("/planning/trajectory", 10);
  goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/planning/ee_goal", 100);
  ros::AsyncSpinner spinner(3);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
