// The planning nodelet's helpers without roscore: goal and state conversions (body-frame
// odometry twist), the start state of a replan, the robot hull faces and the plan markers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "am_planning/nodelets/planning/planning_messages.h"
#include "am_planning/nodelets/planning/planning_visualization.h"

using namespace am_planning;
using namespace am_planning::ros_adapter;

namespace {

geometry_msgs::Quaternion yawQuat(double yaw) {
  geometry_msgs::Quaternion q;
  q.w = std::cos(0.5 * yaw);
  q.z = std::sin(0.5 * yaw);
  return q;
}

/// One segment of 2 s: x = -1 + 0.5 t + 0.25 t^2 (moving), yaw = 0.1 t, joints theta0 + 0.05 t.
CoupledTrajectory movingTrajectory() {
  PolynomialSegment p, y, j;
  p.duration = y.duration = j.duration = 2.0;
  p.coeffs = Eigen::MatrixXd::Zero(3, 6);
  p.coeffs(0, 0) = -1.0;
  p.coeffs(0, 1) = 0.5;
  p.coeffs(0, 2) = 0.25;
  p.coeffs(2, 0) = 0.6;
  y.coeffs = Eigen::MatrixXd::Zero(1, 4);
  y.coeffs(0, 1) = 0.1;
  j.coeffs = Eigen::MatrixXd::Zero(2, 4);
  j.coeffs(0, 0) = 0.6;
  j.coeffs(0, 1) = 0.05;
  j.coeffs(1, 0) = -0.9;
  CoupledTrajectory t;
  t.position = PiecewisePolynomial({p});
  t.yaw = PiecewisePolynomial({y});
  t.joints = PiecewisePolynomial({j});
  return t;
}

}  // namespace

TEST(PlanningMessages, OdometryTwistIsRotatedFromBodyToWorld) {
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(10, 0);
  odom.pose.pose.position.x = 1.0;
  odom.pose.pose.orientation = yawQuat(M_PI / 2);
  odom.twist.twist.linear.x = 1.0;  // forward in the body frame = +y in the world
  MeasuredState s;
  std::string why;
  ASSERT_TRUE(storeOdometry(odom, ros::Time(11, 0), &s, &why)) << why;
  EXPECT_NEAR(s.velocity.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.velocity.y(), 1.0, 1e-12);
  EXPECT_NEAR(yawOf(s.orientation), M_PI / 2, 1e-12);
  EXPECT_EQ(s.odom_stamp, ros::Time(10, 0));
  odom.pose.pose.orientation = geometry_msgs::Quaternion();  // all zero
  odom.pose.pose.orientation.w = 0.0;
  EXPECT_FALSE(storeOdometry(odom, ros::Time(11, 0), &s, &why));
}

TEST(PlanningMessages, JointStatesAreFoundByName) {
  sensor_msgs::JointState js;
  js.name = {"gripper", "joint2", "joint1"};
  js.position = {0.0, -0.9, 0.6};
  js.velocity = {0.0, 0.02, 0.01};
  MeasuredState s;
  std::string why;
  ASSERT_TRUE(storeJointState(js, {"joint1", "joint2"}, ros::Time(5, 0), &s, &why)) << why;
  EXPECT_DOUBLE_EQ(s.joints(0), 0.6);
  EXPECT_DOUBLE_EQ(s.joints(1), -0.9);
  EXPECT_DOUBLE_EQ(s.joint_rates(1), 0.02);
  EXPECT_EQ(s.joints_stamp, ros::Time(5, 0));  // no header stamp: the receive time
  EXPECT_FALSE(storeJointState(js, {"joint1", "elbow"}, ros::Time(5, 0), &s, &why));
  EXPECT_NE(why.find("elbow"), std::string::npos);
}

TEST(PlanningMessages, PoseGoalDirectionIsTheXAxis) {
  geometry_msgs::PoseStamped pose;
  pose.header.frame_id = "map";
  pose.pose.position.x = 1.6;
  pose.pose.orientation = yawQuat(-M_PI / 2);
  GoalRequest g;
  std::string why;
  ASSERT_TRUE(goalFromPose(pose, DirectionMode::kFixed, Envelope::kSphere, &g, &why)) << why;
  EXPECT_EQ(g.goal.mode, DirectionMode::kFixed);
  EXPECT_EQ(g.envelope, Envelope::kSphere);
  EXPECT_NEAR((g.goal.direction - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  pose.pose.orientation = geometry_msgs::Quaternion();
  pose.pose.orientation.w = 0.0;
  EXPECT_FALSE(goalFromPose(pose, DirectionMode::kFixed, Envelope::kPolyhedron, &g, &why));
  EXPECT_TRUE(goalFromPose(pose, DirectionMode::kNone, Envelope::kPolyhedron, &g, &why));  // position only
  pose.pose.orientation.w = 2.0;  // unnormalised: refused, whatever the mode
  EXPECT_FALSE(goalFromPose(pose, DirectionMode::kFixed, Envelope::kPolyhedron, &g, &why));
  EXPECT_NE(why.find("norm 2"), std::string::npos) << why;
  EXPECT_FALSE(goalFromPose(pose, DirectionMode::kNone, Envelope::kPolyhedron, &g, &why));
  pose.pose.orientation.w = 1.0005;  // rounding of a unit quaternion: accepted
  EXPECT_TRUE(goalFromPose(pose, DirectionMode::kFixed, Envelope::kPolyhedron, &g, &why)) << why;
}

TEST(PlanningMessages, EeGoalMessagesAreValidated) {
  am_msgs::EeGoal m;
  m.position.x = 1.0;
  m.direction_mode = am_msgs::EeGoal::DIRECTION_FIXED;
  m.direction.y = -2.0;
  GoalRequest g;
  std::string why;
  ASSERT_TRUE(goalFromMsg(m, &g, &why)) << why;
  EXPECT_NEAR((g.goal.direction - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);  // normalised
  m.direction.y = 0.0;
  EXPECT_FALSE(goalFromMsg(m, &g, &why));
  m.direction_mode = am_msgs::EeGoal::DIRECTION_RANGE;
  m.direction_min.x = 0.5;
  m.direction_max.x = 0.4;
  EXPECT_FALSE(goalFromMsg(m, &g, &why));
  EXPECT_NE(why.find("min > max"), std::string::npos);
  m.direction_mode = 9;
  EXPECT_FALSE(goalFromMsg(m, &g, &why));
  m.direction_mode = am_msgs::EeGoal::DIRECTION_NONE;
  m.envelope = 4;
  EXPECT_FALSE(goalFromMsg(m, &g, &why));
  m.envelope = am_msgs::EeGoal::ENVELOPE_SPHERE;
  m.position.z = std::nan("");
  EXPECT_FALSE(goalFromMsg(m, &g, &why));
}

TEST(PlanningMessages, ReplanInFlightStartsFromTheReference) {
  const RobotConfig robot;
  ActivePlan active;
  active.trajectory = movingTrajectory();
  active.start = ros::Time(100, 0);
  active.valid = true;
  MeasuredState measured;
  measured.position = Eigen::Vector3d(-0.4, 0.05, 0.6);  // lagging behind the reference a little
  const ros::Time t0(101, 0);                             // 1 s into the trajectory
  StartChoice c = chooseStart(measured, active, t0, robot, 1.0);
  EXPECT_TRUE(c.from_reference);
  EXPECT_TRUE(c.in_motion);
  EXPECT_NEAR(c.start.position.x(), -1.0 + 0.5 + 0.25, 1e-12);
  EXPECT_NEAR(c.start.velocity.x(), 0.5 + 0.5, 1e-12);
  EXPECT_NEAR(c.start.acceleration.x(), 0.5, 1e-12);
  EXPECT_NEAR(c.start.yaw, 0.1, 1e-12);
  EXPECT_NEAR(c.start.yaw_rate, 0.1, 1e-12);
  EXPECT_NEAR(c.start.joints(0), 0.65, 1e-12);
  EXPECT_NEAR(c.start.joint_rates(0), 0.05, 1e-12);

  // After the end: the reference holds its end pose, exactly at rest.
  c = chooseStart(measured, active, ros::Time(105, 0), robot, 5.0);
  EXPECT_TRUE(c.from_reference);
  EXPECT_FALSE(c.in_motion);
  EXPECT_NEAR(c.start.position.x(), 1.0, 1e-12);
  EXPECT_EQ(c.start.velocity.norm(), 0.0);
  EXPECT_EQ(c.start.joint_rates.norm(), 0.0);

  // Far from the reference (e.g. the pilot took over): the measured pose, at rest.
  measured.position = Eigen::Vector3d(3.0, 0.0, 0.6);
  measured.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  measured.joints = Eigen::Vector2d(0.7, -0.8);
  measured.velocity = Eigen::Vector3d(0.2, 0, 0);
  c = chooseStart(measured, active, t0, robot, 1.0);
  EXPECT_FALSE(c.from_reference);
  EXPECT_FALSE(c.note.empty());
  EXPECT_EQ(c.start.position, measured.position);
  EXPECT_NEAR(c.start.yaw, 0.3, 1e-12);
  EXPECT_EQ(c.start.joints, measured.joints);
  EXPECT_EQ(c.start.velocity.norm(), 0.0);

  // No trajectory yet: the measured pose.
  c = chooseStart(measured, ActivePlan(), t0, robot, 1.0);
  EXPECT_FALSE(c.from_reference);
  EXPECT_TRUE(c.note.empty());
}

TEST(PlanningVisualization, HullOfACubeHasSixQuadFacesPointingOut) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior: on no face
  pts.emplace_back(1.0, 1.0, 1.0);  // duplicate corner
  const auto faces = convexHullFaces(pts);
  ASSERT_EQ(faces.size(), 6u);
  const Eigen::Vector3d centre(0.5, 0.5, 0.5);
  for (const HullFace& f : faces) {
    EXPECT_EQ(f.loop.size(), 4u);
    EXPECT_GT(f.normal.dot(pts[f.loop[0]] - centre), 0.0);  // outward
    for (int i : f.loop) EXPECT_NE(i, 8);
    // Counter-clockwise about the outward normal.
    const Eigen::Vector3d n = (pts[f.loop[1]] - pts[f.loop[0]]).cross(pts[f.loop[2]] - pts[f.loop[1]]);
    EXPECT_GT(n.dot(f.normal), 0.0);
  }
}

TEST(PlanningVisualization, RobotHullContainsEveryVertex) {
  const RobotConfig robot;
  const Eigen::Matrix3d R = attitudeFromFlatOutputs(Eigen::Vector3d(0.8, -0.3, 0.2), 0.7);
  const auto pts = robotHullWorld(robot, Eigen::Vector3d(1, 2, 1), R, Eigen::Vector2d(0.6, -0.9));
  ASSERT_EQ(pts.size(), robot.body_vertices.size() + 3);
  const auto faces = convexHullFaces(pts);
  ASSERT_GE(faces.size(), 4u);
  std::set<int> used;
  for (const HullFace& f : faces) {
    for (int i : f.loop) used.insert(i);
    for (const auto& p : pts) EXPECT_LE(f.normal.dot(p - pts[f.loop[0]]), 1e-9);
  }
  // Rotor tips, elbow and end-effector are corners (the shoulder may lie inside).
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i != robot.body_vertices.size()) {
      EXPECT_TRUE(used.count(static_cast<int>(i))) << "vertex " << i;
    }
  }
  // The end-effector through the rotation, as armForwardKinematics says.
  const ChainPoints k = armForwardKinematics(robot, Eigen::Vector2d(0.6, -0.9));
  EXPECT_NEAR((pts.back() - (Eigen::Vector3d(1, 2, 1) + R * k.endEffector())).norm(), 0.0, 1e-12);
}

TEST(PlanningVisualization, PlanMarkersShowPathsHullsArmsAndGoal) {
  const RobotConfig robot;
  VisualizationConfig viz;
  viz.hull_instants = 5;
  viz.path_samples = 50;
  EeGoal goal;
  goal.mode = DirectionMode::kFixed;
  goal.direction = Eigen::Vector3d(0, -1, 0);
  const auto arr = planMarkers(movingTrajectory(), robot, goal, viz, "map", ros::Time(1, 0));
  ASSERT_FALSE(arr.markers.empty());
  EXPECT_EQ(arr.markers[0].action, visualization_msgs::Marker::DELETEALL);
  std::map<std::string, int> count;
  for (const auto& m : arr.markers) {
    ++count[m.ns];
    if (m.ns == "multirotor_path") {
      EXPECT_EQ(m.points.size(), 50u);
      EXPECT_FLOAT_EQ(m.color.r, viz.trajectory_color[0]);
      EXPECT_FLOAT_EQ(m.color.g, viz.trajectory_color[1]);
      EXPECT_NEAR(m.points.back().x, 1.0, 1e-12);
    }
    if (m.action == visualization_msgs::Marker::ADD) {
      EXPECT_EQ(m.header.frame_id, "map");
    }
  }
  EXPECT_EQ(count["ee_path"], 1);
  EXPECT_EQ(count["robot_hull"], 5);
  EXPECT_EQ(count["robot_hull_edges"], 5);
  EXPECT_EQ(count["arm_start"], 3);
  EXPECT_EQ(count["arm_goal"], 3);
  EXPECT_EQ(count["ee_goal"], 1);
}

TEST(PlanningMessages, ResultCarriesTheAudit) {
  PlanResult res;
  res.status = PlanStatus::kSolverFailure;
  res.reason = "audit: robot hull intersects an obstacle box by 0.01 m at t = 2 s";
  res.stats.audit.samples = 901;
  res.stats.audit.dt = 0.01;
  res.stats.audit.min_box_separation_m = -0.01;
  res.stats.audit.min_voxel_separation_m = 0.03;
  res.stats.audit_violation = res.reason;
  res.stats.audit_repairs = 2;
  res.stats.audit_time_ms = 1.5;
  res.stats.search_clearance_m = 0.35;
  res.stats.corridor_attempts = 2;
  res.stats.windows = 5;
  res.stats.window_refit = true;
  const RobotConfig robot;
  am_msgs::PlanResult m = resultToMsg(7, res, robot, "map", ros::Time(1.0));
  EXPECT_DOUBLE_EQ(m.stats.search_clearance_m, 0.35);
  EXPECT_EQ(m.stats.corridor_attempts, 2u);
  EXPECT_EQ(m.stats.windows, 5u);
  EXPECT_TRUE(m.stats.window_refit);
  EXPECT_FALSE(m.stats.audit_passed);
  EXPECT_EQ(m.stats.audit_violation, res.reason);
  EXPECT_DOUBLE_EQ(m.stats.audit_dt_s, 0.01);
  EXPECT_DOUBLE_EQ(m.stats.audit_min_box_separation_m, -0.01);
  EXPECT_DOUBLE_EQ(m.stats.audit_min_voxel_separation_m, 0.03);
  EXPECT_EQ(m.stats.audit_repairs, 2u);
  // A passed audit (and a result that never reached the audit) read as such.
  res.stats.audit_violation.clear();
  EXPECT_TRUE(resultToMsg(7, res, robot, "map", ros::Time(1.0)).stats.audit_passed);
  res.stats.audit.samples = 0;
  EXPECT_FALSE(resultToMsg(7, res, robot, "map", ros::Time(1.0)).stats.audit_passed);
}

TEST(PlanningMessages, AReplanStartsFromThePlanTheBridgeFlies) {
  std::deque<ActivePlan> recent(3);
  for (int i = 0; i < 3; ++i) {
    recent[i].valid = true;
    recent[i].plan_id = 5 + i;
    recent[i].published = ros::Time(100 + i, 0);
  }
  std::string note;
  BridgeReport report;  // no bridge reports: the newest
  EXPECT_EQ(flownPlan(recent, report, ros::Time(110, 0), 0.3, &note).plan_id, 7u);
  report.known = true;
  report.plan_id = 7;
  EXPECT_EQ(flownPlan(recent, report, ros::Time(110, 0), 0.3, &note).plan_id, 7u);
  report.plan_id = 6;  // plan 7 was refused: the bridge still flies 6
  EXPECT_EQ(flownPlan(recent, report, ros::Time(102, 100000000), 0.3, &note).plan_id, 7u);  // not reported yet
  const ActivePlan f = flownPlan(recent, report, ros::Time(102, 500000000), 0.3, &note);
  EXPECT_TRUE(f.valid);
  EXPECT_EQ(f.plan_id, 6u);
  EXPECT_NE(note.find("replanning from plan 6"), std::string::npos) << note;
  report.plan_id = 0;  // abandoned by the bridge
  EXPECT_FALSE(flownPlan(recent, report, ros::Time(110, 0), 0.3, &note).valid);
  EXPECT_NE(note.find("measured state"), std::string::npos) << note;
  EXPECT_FALSE(flownPlan({}, report, ros::Time(110, 0), 0.3, &note).valid);
  EXPECT_FALSE(flownPlan(recent, report, ros::Time(50, 0), 0.3, &note).valid);  // the clock jumped back
}
