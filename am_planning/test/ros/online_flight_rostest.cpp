// rostest client of test/online_*.test: a goal flown from an empty map with the simulated
// sensor (issue 18, section 6). The real nodelets; simulated time; waits on conditions only.
//  1. The goal goes through planning/execute_ee_goal; with ~expect_success the action succeeds
//     once, the end-effector measured within ~position_tolerance (and ~direction_tolerance_deg
//     for a fixed direction); without it, a success is measured the same way and any other end
//     is ABORTED with a reason.
//  2. The flown hull (odometry attitude + measured joints) never touches the true geometry
//     (the scenario's boxes, yawed ones included), whatever the outcome.
//  3. Every committed trajectory (planning/committed), stopping tail included, lies in space
//     observed free in the map of the revision it was committed on (mapping/map_snapshot):
//     swept hull every 5 ms against every cell not known free, with no margin.
#include <actionlib/client/simple_action_client.h>
#include <am_msgs/CommittedTrajectory.h>
#include <am_msgs/ExecuteEeGoalAction.h>
#include <am_msgs/MapSnapshot.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "am_mapping/ros/map_snapshot.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/ros/trajectory_conversions.h"
#include "am_planning/safety/commitment.h"
#include "am_planning/safety/trajectory_audit.h"

using namespace am_planning;

namespace {

struct Flight {
  std::mutex mutex;
  io::Scenario scenario;
  std::vector<std::string> joint_names;
  bool have_joints{false}, have_odom{false};
  Eigen::Vector2d joints{Eigen::Vector2d::Zero()};
  int samples{0}, contacts{0};
  std::string first_contact;
  std::map<uint64_t, am_msgs::MapSnapshot::ConstPtr> snapshots;
  std::vector<am_msgs::CommittedTrajectory::ConstPtr> committed;
};
Flight flight;

void onJoints(const sensor_msgs::JointState::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(flight.mutex);
  for (int j = 0; j < 2; ++j)
    for (std::size_t i = 0; i < m->name.size() && i < m->position.size(); ++i)
      if (m->name[i] == flight.joint_names[size_t(j)]) flight.joints(j) = m->position[i];
  flight.have_joints = true;
}

void onOdometry(const nav_msgs::Odometry::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(flight.mutex);
  flight.have_odom = true;
  if (!flight.have_joints) return;
  CoupledState s;
  s.position = Eigen::Vector3d(m->pose.pose.position.x, m->pose.pose.position.y, m->pose.pose.position.z);
  const auto& q = m->pose.pose.orientation;
  s.R_W_B = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  s.joints = flight.joints;
  const std::vector<Eigen::Vector3d> hull = robotHullWorld(flight.scenario.robot, s);
  ++flight.samples;
  for (const auto& box : flight.scenario.map.boxes)
    if (hullIntersectsBox(hull, box)) {
      if (flight.contacts++ == 0)
        flight.first_contact = "hull at [" + std::to_string(s.position.x()) + ", " + std::to_string(s.position.y()) +
                               ", " + std::to_string(s.position.z()) + "] touches a box";
    }
}

void onCommitted(const am_msgs::CommittedTrajectory::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(flight.mutex);
  flight.committed.push_back(m);
}

void onSnapshot(const am_msgs::MapSnapshot::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(flight.mutex);
  flight.snapshots[m->revision] = m;
}

bool waitFor(const std::function<bool()>& done, double wall_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.02).sleep();
  }
  return done();
}

am_msgs::EeGoal goalMessage(const io::Scenario& sc) {
  am_msgs::EeGoal g;
  g.header.frame_id = "map";
  const EeGoal& goal = sc.request.goal;
  g.position.x = goal.position.x();
  g.position.y = goal.position.y();
  g.position.z = goal.position.z();
  g.direction_mode = uint8_t(goal.mode);
  g.direction.x = goal.direction.x();
  g.direction.y = goal.direction.y();
  g.direction.z = goal.direction.z();
  g.direction_min.x = goal.direction_min.x();
  g.direction_min.y = goal.direction_min.y();
  g.direction_min.z = goal.direction_min.z();
  g.direction_max.x = goal.direction_max.x();
  g.direction_max.y = goal.direction_max.y();
  g.direction_max.z = goal.direction_max.z();
  g.envelope = am_msgs::EeGoal::ENVELOPE_POLYHEDRON;
  return g;
}

/// Audits every committed trajectory against the map of its revision; returns how many.
int auditCommitted() {
  std::vector<am_msgs::CommittedTrajectory::ConstPtr> committed;
  std::map<uint64_t, am_msgs::MapSnapshot::ConstPtr> snapshots;
  {
    std::lock_guard<std::mutex> lock(flight.mutex);
    committed = flight.committed;
    snapshots = flight.snapshots;
  }
  int audited = 0;
  for (const auto& c : committed) {
    const auto it = snapshots.find(c->map_revision);
    EXPECT_NE(it, snapshots.end()) << "no map snapshot of revision " << c->map_revision << " (plan "
                                   << c->trajectory.plan_id << ")";
    if (it == snapshots.end()) continue;
    const std::unique_ptr<am_mapping::OccupancyMap> map = am_mapping::ros_util::mapFromSnapshot(*it->second);
    CoupledTrajectory traj;
    std::string why;
    EXPECT_TRUE(ros_conv::fromMsg(c->trajectory, &traj, &why)) << why;
    if (traj.empty()) continue;
    const MapCollision hit =
        firstBlockedContact(flight.scenario.robot, traj, 0.0, traj.duration(), *map->blockedGrid(), 0.005, 0.0);
    EXPECT_FALSE(hit.collides) << "committed plan " << c->trajectory.plan_id << " enters space not known free in map "
                               << c->map_revision << " at t = " << hit.t << " s, cell [" << hit.voxel.transpose()
                               << "]";
    ++audited;
  }
  return audited;
}

}  // namespace

TEST(OnlineFlight, FliesFromAnEmptyMapCommittingOnlyToObservedFreeSpace) {
  ros::NodeHandle nh, pnh("~");
  const bool expect_success = pnh.param("expect_success", true);
  const double tolerance = pnh.param("position_tolerance", 0.05);
  const double direction_tolerance = pnh.param("direction_tolerance_deg", 3.0);
  const double timeout = pnh.param("timeout", 240.0);  // wall s
  std::string odom_topic, joints_topic;
  ASSERT_TRUE(ros::param::get("/planning/odom_topic", odom_topic));
  ASSERT_TRUE(ros::param::get("/planning/joint_state_topic", joints_topic));
  ASSERT_TRUE(ros::param::get("/planning/joint_names", flight.joint_names));
  ros::Subscriber js = nh.subscribe(joints_topic, 50, onJoints);
  ros::Subscriber od = nh.subscribe(odom_topic, 50, onOdometry);
  ros::Subscriber cs = nh.subscribe("/planning/committed", 50, onCommitted);
  ros::Subscriber ms = nh.subscribe("/mapping/map_snapshot", 200, onSnapshot);
  ASSERT_TRUE(waitFor([] { std::lock_guard<std::mutex> l(flight.mutex); return flight.have_odom; }, 60.0));
  actionlib::SimpleActionClient<am_msgs::ExecuteEeGoalAction> client("/planning/execute_ee_goal", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  am_msgs::ExecuteEeGoalGoal goal;
  goal.goal = goalMessage(flight.scenario);
  goal.execute = true;
  client.sendGoal(goal);
  ASSERT_TRUE(waitFor([&] { return client.getState().isDone(); }, timeout)) << "the action did not end";
  const auto state = client.getState();
  const am_msgs::ExecuteEeGoalResultConstPtr result = client.getResult();
  ROS_INFO_STREAM("action " << state.toString() << ": " << state.getText() << "; plan status "
                            << int(result->plan.status) << ": " << result->plan.reason);
  if (expect_success) {
    EXPECT_EQ(state.state_, actionlib::SimpleClientGoalState::SUCCEEDED) << state.getText();
  }
  if (state.state_ != actionlib::SimpleClientGoalState::SUCCEEDED) {
    // Not reached: it must say why (an online outcome with its reason), never just stop.
    EXPECT_EQ(state.state_, actionlib::SimpleClientGoalState::ABORTED) << state.getText();
    EXPECT_FALSE(result->plan.reason.empty());
  }
  if (expect_success || state.state_ == actionlib::SimpleClientGoalState::SUCCEEDED) {  // a success is measured
    EXPECT_LE(result->position_error, tolerance);
    EXPECT_GE(result->position_error, 0.0);
    if (goal.goal.direction_mode == am_msgs::EeGoal::DIRECTION_FIXED) {
      EXPECT_LE(result->direction_error_deg, direction_tolerance);
    }
  }
  // The snapshot of the last commit's revision may still be on its way.
  waitFor([] {
    std::lock_guard<std::mutex> l(flight.mutex);
    return flight.committed.empty() || flight.snapshots.count(flight.committed.back()->map_revision) > 0;
  }, 10.0);
  const int audited = auditCommitted();
  std::lock_guard<std::mutex> lock(flight.mutex);
  ROS_INFO_STREAM(audited << " committed trajectories audited; " << flight.samples << " odometry samples, "
                          << flight.contacts << " in contact");
  EXPECT_GT(audited, 0);
  EXPECT_GT(flight.samples, 50);
  EXPECT_EQ(flight.contacts, 0) << flight.first_contact;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "online_flight_rostest");
  ros::NodeHandle pnh("~");
  std::string scenario;
  if (!pnh.getParam("scenario_file", scenario)) {
    ROS_FATAL("~scenario_file is required");
    return 1;
  }
  flight.scenario = io::loadScenario(scenario);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
