#include <gtest/gtest.h>

#include "am_planning/execution/setpoint_sampler.h"

using namespace am_planning;

namespace {

/// Straight-line rest-to-rest move from p0 along +x by `dist` in T seconds (quintic), yaw
/// and joints moving linearly-smooth too (cubic).
CoupledTrajectory makeMove(const Eigen::Vector3d& p0, double dist, double T) {
  PolynomialSegment pos, yaw, jnt;
  pos.duration = yaw.duration = jnt.duration = T;
  pos.coeffs = Eigen::MatrixXd::Zero(3, 6);
  pos.coeffs.col(0) = p0;
  // s(tau) = dist * (10 r^3 - 15 r^4 + 6 r^5), r = tau / T
  pos.coeffs(0, 3) = 10 * dist / std::pow(T, 3);
  pos.coeffs(0, 4) = -15 * dist / std::pow(T, 4);
  pos.coeffs(0, 5) = 6 * dist / std::pow(T, 5);
  yaw.coeffs = Eigen::MatrixXd::Zero(1, 4);
  yaw.coeffs(0, 0) = 0.1;
  jnt.coeffs = Eigen::MatrixXd::Zero(2, 4);
  jnt.coeffs(0, 0) = 0.6;
  jnt.coeffs(1, 0) = -0.9;
  // joint 1: +0.3 rad rest to rest (3 r^2 - 2 r^3)
  jnt.coeffs(0, 2) = 3 * 0.3 / (T * T);
  jnt.coeffs(0, 3) = -2 * 0.3 / (T * T * T);
  CoupledTrajectory t;
  t.position = PiecewisePolynomial({pos});
  t.yaw = PiecewisePolynomial({yaw});
  t.joints = PiecewisePolynomial({jnt});
  return t;
}

/// A generous envelope for these tests (the moves below are quick); the envelope itself is
/// tested in trajectory_guard_test.cpp.
SamplerConfig testConfig() {
  SamplerConfig c;
  c.guard.geofence_min = Eigen::Vector3d(-5, -5, -1);
  c.guard.geofence_max = Eigen::Vector3d(5, 5, 4);
  c.guard.v_max.setConstant(3.0);
  c.guard.a_max.setConstant(3.0);
  c.guard.yaw_rate_max = 1.0;
  c.guard.joint_rate_max.setConstant(1.0);
  c.guard.max_start_offset_m = 0.5;
  c.guard.max_start_yaw_offset = 0.2;
  return c;
}

}  // namespace

TEST(SetpointSampler, NothingToHoldBeforeOdometry) {
  SetpointSampler s{testConfig()};
  const Setpoint sp = s.sample(10.0);
  EXPECT_FALSE(sp.valid);
  EXPECT_EQ(sp.status, "hold: no odometry yet");
  EXPECT_NE(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 10.0, 10.0), "");
}

TEST(SetpointSampler, TheFirstJointStateAfterTheHoldStartedIsNoJump) {
  // Odometry first, the joint states later (a loaded start-up): the hold streamed without a
  // joint command; the arm's pose then joins it, which is not a setpoint jump.
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.1, 9.95);
  Setpoint sp = s.sample(10.0);
  ASSERT_TRUE(sp.valid);
  EXPECT_FALSE(sp.has_joints);
  s.updateJoints(jointVector({0.6, -0.9}), 10.0);
  s.updateOdometry({-1, 0, 0.6}, 0.1, 10.0);
  sp = s.sample(10.02);
  ASSERT_TRUE(sp.valid);
  EXPECT_TRUE(sp.has_joints);
  EXPECT_TRUE(sp.joints.isApprox(Eigen::Vector2d(0.6, -0.9)));
  EXPECT_EQ(sp.status, "hold: no trajectory yet");
  EXPECT_EQ(s.setpointJumpsRefused(), 0u);
}

TEST(SetpointSampler, HoldsTheFirstOdometryPoseThenTracksThenHoldsTheEnd) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.1, 9.95);
  s.updateJoints(jointVector({0.6, -0.9}), 9.95);
  s.updateOdometry({-0.98, 0.01, 0.61}, 0.12, 9.99);  // later odometry does not move the hold pose
  s.updateJoints(jointVector({0.6, -0.9}), 9.99);
  Setpoint sp = s.sample(10.0);
  ASSERT_TRUE(sp.valid);
  EXPECT_FALSE(sp.tracking);
  EXPECT_EQ(sp.status, "hold: no trajectory yet");
  EXPECT_TRUE(sp.position.isApprox(Eigen::Vector3d(-1, 0, 0.6)));
  EXPECT_DOUBLE_EQ(sp.yaw, 0.1);
  EXPECT_TRUE(sp.has_joints);
  EXPECT_TRUE(sp.velocity.isZero());

  EXPECT_EQ(s.committedPlan(), 0u);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 4, 10.1, 10.0), "");
  EXPECT_EQ(s.committedPlan(), 4u);  // queued
  sp = s.sample(10.05);  // before its start: still the hold
  EXPECT_FALSE(sp.tracking);
  EXPECT_EQ(sp.status, "hold: waiting for plan 4 to start");
  EXPECT_NEAR(sp.position.x(), -1.0, 1e-12);

  s.updateOdometry({-0.5, 0, 0.6}, 0.1, 11.1);
  s.updateJoints(jointVector({0.6, -0.9}), 11.1);
  sp = s.sample(11.1);  // mid-way (r = 0.5): half the distance, peak velocity 15/8 * dist / T
  EXPECT_TRUE(sp.tracking);
  EXPECT_EQ(sp.plan_id, 4u);
  EXPECT_EQ(sp.status, "tracking plan 4 (T = 2.00 s)");
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
  EXPECT_NEAR(sp.velocity.x(), 15.0 / 8.0 * 1.0 / 2.0, 1e-9);
  EXPECT_NEAR(sp.joints(0), 0.75, 1e-9);
  JointPoint jp;
  ASSERT_TRUE(s.jointsAt(11.1 + 0.02, &jp));
  EXPECT_GT(jp.position(0), sp.joints(0));
  EXPECT_GT(jp.velocity(0), 0.0);

  s.updateOdometry({0.0, 0, 0.6}, 0.1, 12.2);
  s.updateJoints(jointVector({0.6, -0.9}), 12.2);
  sp = s.sample(12.2);  // past the end: hold the final state
  EXPECT_FALSE(sp.tracking);
  EXPECT_TRUE(sp.valid);
  EXPECT_EQ(sp.status, "hold: trajectory of plan 4 finished");
  EXPECT_EQ(s.committedPlan(), 4u);  // held at its end
  EXPECT_NEAR(sp.position.x(), 0.0, 1e-9);
  EXPECT_NEAR(sp.joints(0), 0.9, 1e-9);
  EXPECT_TRUE(sp.velocity.isZero());
  ASSERT_TRUE(s.jointsAt(13.0, &jp));
  EXPECT_NEAR(jp.position(0), 0.9, 1e-9);
  EXPECT_TRUE(jp.velocity.isZero());
}

TEST(SetpointSampler, RefusesTrajectoriesStartingTooLongAgoOrFarAway) {
  SamplerConfig cfg = testConfig();
  cfg.max_start_lag_s = 0.3;
  SetpointSampler s{cfg};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 20.0);
  s.updateJoints(jointVector({0.6, -0.9}), 20.0);
  const std::string why = s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 19.5, 20.0);
  EXPECT_NE(why.find("0.50 s in the past"), std::string::npos) << why;
  EXPECT_FALSE(s.sample(20.0).tracking);
  EXPECT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 2, 19.8, 20.0), "");  // 0.2 s late is fine
  EXPECT_TRUE(s.sample(20.0).tracking);
  const std::string far = s.offerTrajectory(makeMove({1, 0, 0.6}, 1.0, 2.0), 3, 20.0, 20.0);
  EXPECT_NE(far.find("m from the commanded position"), std::string::npos) << far;
  EXPECT_EQ(s.sample(20.01).plan_id, 2u);  // the refused plan did not replace the active one
}

TEST(SetpointSampler, AReplanStartingLaterTakesOverAtItsStart) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 30.0);
  s.updateJoints(jointVector({0.6, -0.9}), 30.0);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 30.0, 30.0), "");
  EXPECT_TRUE(s.sample(30.5).tracking);
  // Replan at 30.5 starting at 31.0 from plan 1's state then (x = -0.5 at 0.94 m/s).
  s.updateOdometry({-0.8, 0, 0.6}, 0.0, 30.5);
  s.updateJoints(jointVector({0.6, -0.9}), 30.5);
  const CoupledTrajectory plan1 = makeMove({-1, 0, 0.6}, 1.0, 2.0);
  // Starting at rest there would jump the velocity command: refused.
  const std::string from_rest = s.offerTrajectory(makeMove({-0.5, 0, 0.6}, 1.0, 2.0), 2, 31.0, 30.5);
  EXPECT_NE(from_rest.find("m/s from the commanded velocity"), std::string::npos) << from_rest;
  ASSERT_EQ(s.offerTrajectory(plan1.tailFrom(1.0), 2, 31.0, 30.5), "");
  Setpoint sp = s.sample(30.8);  // still plan 1
  EXPECT_EQ(sp.plan_id, 1u);
  EXPECT_EQ(sp.status, "tracking plan 1 (T = 2.00 s), plan 2 queued");
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 31.0);
  s.updateJoints(jointVector({0.6, -0.9}), 31.0);
  sp = s.sample(31.0);
  EXPECT_EQ(sp.plan_id, 2u);
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
  // A replan that would jump the command is refused.
  const std::string jump = s.offerTrajectory(makeMove({0.5, 0, 0.6}, 1.0, 2.0), 3, 31.2, 31.0);
  EXPECT_NE(jump.find("from the commanded position"), std::string::npos) << jump;
}

TEST(SetpointSampler, RefusesJointLimitViolations) {
  SamplerConfig cfg = testConfig();
  cfg.guard.joint_max(0) = 0.8;  // the move goes to 0.9
  SetpointSampler s{cfg};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 5.0);
  s.updateJoints(jointVector({0.6, -0.9}), 5.0);
  const std::string why = s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 5.0, 5.0);
  EXPECT_NE(why.find("joint 1"), std::string::npos) << why;
}

TEST(SetpointSampler, StaleOdometryAbandonsTheTrajectoryAndHolds) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 5.0);
  s.updateJoints(jointVector({0.6, -0.9}), 5.0);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 7, 5.0, 5.0), "");
  EXPECT_TRUE(s.sample(5.4).tracking);
  Setpoint sp = s.sample(6.0);  // odometry 1.0 s old
  EXPECT_FALSE(sp.tracking);
  EXPECT_TRUE(sp.valid);
  EXPECT_EQ(sp.status.rfind("hold: odometry stale", 0), 0u) << sp.status;
  // Held where the command was at the moment it went stale (t = 1.0 s: half way).
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
  EXPECT_TRUE(sp.velocity.isZero());
  EXPECT_NE(s.offerTrajectory(makeMove({-0.5, 0, 0.6}, 1.0, 2.0), 8, 6.0, 6.0), "");
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 6.1);
  s.updateJoints(jointVector({0.6, -0.9}), 6.1);
  sp = s.sample(6.1);  // odometry back: still holding, reason kept
  EXPECT_FALSE(sp.tracking);
  EXPECT_NE(sp.status.find("abandoned"), std::string::npos) << sp.status;
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
}

TEST(SetpointSampler, OutsideOffboardTheHoldFollowsTheVehicle) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 1.0);
  s.updateJoints(jointVector({0.6, -0.9}), 1.0);
  EXPECT_NEAR(s.sample(1.0).position.z(), 0.6, 1e-12);  // no mode known: first odometry
  s.updateFcuMode(false);
  s.updateOdometry({-1, 0, 1.4}, 0.2, 2.0);  // the pilot climbs in POSCTL
  s.updateJoints(jointVector({0.6, -0.9}), 2.0);
  Setpoint sp = s.sample(2.0);
  EXPECT_EQ(sp.status, "hold: FCU not in OFFBOARD, following the odometry");
  EXPECT_NEAR(sp.position.z(), 1.4, 1e-12);
  EXPECT_NEAR(sp.yaw, 0.2, 1e-12);
  EXPECT_EQ(s.offerTrajectory(makeMove({-1, 0, 1.4}, 1.0, 2.0), 1, 2.0, 2.0), "FCU not in OFFBOARD");
  s.updateFcuMode(true);  // OFFBOARD engaged: hold where it is
  s.updateOdometry({-1, 0, 1.45}, 0.2, 2.1);
  s.updateJoints(jointVector({0.6, -0.9}), 2.1);
  sp = s.sample(2.1);
  EXPECT_NEAR(sp.position.z(), 1.4, 1e-12);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 1.4}, 1.0, 2.0), 2, 2.1, 2.1), "");
  EXPECT_TRUE(s.sample(2.5).tracking);
  s.updateFcuMode(false);  // pilot takes over mid-flight
  s.updateOdometry({-0.9, 0, 1.4}, 0.2, 2.6);
  s.updateJoints(jointVector({0.6, -0.9}), 2.6);
  sp = s.sample(2.6);
  EXPECT_FALSE(sp.tracking);
  EXPECT_NE(sp.status.find("plan 2 abandoned"), std::string::npos) << sp.status;
  EXPECT_NEAR(sp.position.x(), -0.9, 1e-12);
  s.updateFcuMode(true);
  EXPECT_FALSE(s.sample(2.7).tracking);  // not resumed
}

TEST(SetpointSampler, ValidatesItsConfig) {
  SamplerConfig cfg = testConfig();
  EXPECT_EQ(cfg.validate(), "");
  cfg.odom_timeout_s = 0.0;
  cfg.guard.joint_min(1) = 2.0;
  const std::string why = cfg.validate();
  EXPECT_NE(why.find("odom_timeout_s"), std::string::npos);
  EXPECT_NE(why.find("joint_min[1]"), std::string::npos);
}

TEST(SetpointSampler, NeverStreamsASetpointThatJumps) {
  // An 8 ms bump of 0.4 m between two dense-check samples: p(tau) = K tau^3 (T - tau)^3 has
  // zero value, velocity and acceleration at both ends, so the whole-trajectory check (every
  // 10 ms) cannot see it. The step check of each streamed setpoint does.
  const double Tb = 0.008, K = 0.4 * 64.0 / std::pow(Tb, 6);
  auto constant = [](int dim, double duration, const Eigen::VectorXd& value, int cols) {
    PolynomialSegment s;
    s.duration = duration;
    s.coeffs = Eigen::MatrixXd::Zero(dim, cols);
    s.coeffs.col(0) = value;
    return s;
  };
  const Eigen::Vector3d p0(-1, 0, 0.6);
  PolynomialSegment bump = constant(3, Tb, p0, 7);
  // tau^3 (T - tau)^3 = T^3 tau^3 - 3 T^2 tau^4 + 3 T tau^5 - tau^6
  bump.coeffs(0, 3) = K * std::pow(Tb, 3);
  bump.coeffs(0, 4) = -3 * K * Tb * Tb;
  bump.coeffs(0, 5) = 3 * K * Tb;
  bump.coeffs(0, 6) = -K;
  CoupledTrajectory t;
  // Segments: 0.101 s still, the bump over [0.101, 0.109], 1 s still.
  t.position = PiecewisePolynomial({constant(3, 0.101, p0, 7), bump, constant(3, 1.0, p0, 7)});
  const Eigen::VectorXd yaw = Eigen::VectorXd::Zero(1), q = Eigen::Vector2d(0.6, -0.9);
  t.yaw = PiecewisePolynomial({constant(1, 0.101, yaw, 1), constant(1, Tb, yaw, 1), constant(1, 1.0, yaw, 1)});
  t.joints = PiecewisePolynomial({constant(2, 0.101, q, 1), constant(2, Tb, q, 1), constant(2, 1.0, q, 1)});

  SetpointSampler s{testConfig()};
  s.updateOdometry(p0, 0.0, 40.0);
  s.updateJoints(jointVector({0.6, -0.9}), 40.0);
  ASSERT_EQ(s.offerTrajectory(t, 9, 40.0, 40.0), "");  // the dense check passes it
  EXPECT_TRUE(s.sample(40.09).tracking);
  const Setpoint sp = s.sample(40.105);  // the middle of the bump: x would be -0.6
  EXPECT_FALSE(sp.tracking);
  EXPECT_NEAR(sp.position.x(), -1.0, 1e-9);  // the previous setpoint, held
  EXPECT_EQ(s.setpointJumpsRefused(), 1u);
  EXPECT_EQ(s.committedPlan(), 0u);  // abandoned
  EXPECT_NE(sp.status.find("setpoint x jumps"), std::string::npos) << sp.status;
  EXPECT_NE(sp.status.find("plan 9 abandoned"), std::string::npos) << sp.status;
  EXPECT_FALSE(s.sample(40.2).tracking);  // not resumed
}

TEST(SetpointSampler, StaleJointStatesHoldBodyAndArm) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 5.0);
  s.updateJoints(jointVector({0.6, -0.9}), 5.0);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 3, 5.0, 5.0), "");
  s.updateOdometry({-0.9, 0, 0.6}, 0.0, 5.4);
  s.updateJoints(jointVector({0.62, -0.9}), 5.4);
  EXPECT_TRUE(s.sample(5.4).tracking);
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 6.0);  // odometry goes on, the joint states stopped at 5.4
  Setpoint sp = s.sample(6.0);
  EXPECT_FALSE(sp.tracking);
  EXPECT_EQ(sp.status.rfind("hold: joint states stale", 0), 0u) << sp.status;
  EXPECT_EQ(s.committedPlan(), 0u);
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);  // the reference at t = 1 s
  EXPECT_NEAR(sp.joints(0), 0.75, 1e-9);     // the arm holds at its reference too
  JointPoint jp;
  ASSERT_TRUE(s.jointsAt(6.5, &jp));
  EXPECT_NEAR(jp.position(0), 0.75, 1e-9);
  EXPECT_TRUE(jp.velocity.isZero());
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 6.1);
  EXPECT_NE(s.offerTrajectory(makeMove({-0.5, 0, 0.6}, 0.5, 2.0), 4, 6.1, 6.1).find("joint states stale"),
            std::string::npos);
  s.updateJoints(jointVector({0.75, -0.9}), 6.2);  // feedback back: still holding until a new trajectory
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 6.2);
  EXPECT_FALSE(s.sample(6.2).tracking);
}

TEST(SetpointSampler, AReplanOfAQueuedPlanContinuesIt) {
  // From a hold, plan 1 is queued to start at 50.4; a replan arriving before that starts at
  // 50.9 from plan 1's state then (moving, away from the odometry): it continues plan 1.
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 50.0);
  s.updateJoints(jointVector({0.6, -0.9}), 50.0);
  const CoupledTrajectory plan1 = makeMove({-1, 0, 0.6}, 1.0, 2.0);
  ASSERT_EQ(s.offerTrajectory(plan1, 1, 50.4, 50.0), "");
  ASSERT_EQ(s.offerTrajectory(plan1.tailFrom(0.5), 2, 50.9, 50.02), "");
  EXPECT_EQ(s.committedPlan(), 2u);
  // A replan from rest at the odometry, taking over after plan 1 started, would jump.
  EXPECT_NE(s.offerTrajectory(makeMove({-1, 0, 0.6}, 0.2, 2.0), 3, 50.9, 50.04), "");
  // Plan 1 still takes over at its start (the replan does not erase it), then plan 2 at its own:
  // the command follows plan 1 throughout.
  EXPECT_EQ(s.sample(50.2).status, "hold: waiting for plan 1 to start");
  for (double t = 50.4; t < 51.5; t += 0.02) {
    s.updateOdometry(plan1.sample(RobotConfig(), std::max(0.0, t - 50.4)).position, 0.1, t);
    s.updateJoints(jointVector({0.6, -0.9}), t);
    const Setpoint sp = s.sample(t);
    ASSERT_TRUE(sp.tracking) << t;
    EXPECT_EQ(sp.plan_id, t < 50.9 - 1e-9 ? 1u : 2u) << t;
    EXPECT_NEAR(sp.position.x(), plan1.sample(RobotConfig(), t - 50.4).position.x(), 1e-6) << t;
  }
}

TEST(SetpointSampler, AReplanStartingBeforeAQueuedPlanReplacesItAndThoseAfter) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 60.0);
  s.updateJoints(jointVector({0.6, -0.9}), 60.0);
  const CoupledTrajectory plan1 = makeMove({-1, 0, 0.6}, 1.0, 2.0);
  ASSERT_EQ(s.offerTrajectory(plan1, 1, 60.4, 60.0), "");
  ASSERT_EQ(s.offerTrajectory(plan1.tailFrom(0.5), 2, 60.9, 60.02), "");
  // Plan 3 from the hold, starting before both: they are dropped, it alone flies.
  const CoupledTrajectory plan3 = makeMove({-1, 0, 0.6}, -0.5, 2.0);
  ASSERT_EQ(s.offerTrajectory(plan3, 3, 60.3, 60.04), "");
  for (double t = 60.3; t < 61.5; t += 0.1) {
    s.updateOdometry({-1, 0, 0.6}, 0.1, t);
    s.updateJoints(jointVector({0.6, -0.9}), t);
    const Setpoint sp = s.sample(t);
    EXPECT_EQ(sp.plan_id, 3u) << t;
    EXPECT_NEAR(sp.position.x(), plan3.sample(RobotConfig(), t - 60.3).position.x(), 1e-6) << t;
  }
}

TEST(SetpointSampler, TimeJumpingBackHoldsAndRecoversOnANewTrajectory) {
  SetpointSampler s{testConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 100.0);
  s.updateJoints(jointVector({0.6, -0.9}), 100.0);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 5, 100.0, 100.0), "");
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 101.0);
  s.updateJoints(jointVector({0.75, -0.9}), 101.0);
  const Setpoint before = s.sample(101.0);
  ASSERT_TRUE(before.tracking);
  // The clock restarts at 10 s: no jump back to the trajectory's start, a hold at the last setpoint.
  Setpoint sp = s.sample(10.0);
  EXPECT_FALSE(sp.tracking);
  EXPECT_NE(sp.status.find("time jumped back by 91.00 s, plan 5 abandoned"), std::string::npos) << sp.status;
  EXPECT_NEAR((sp.position - before.position).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.committedPlan(), 0u);
  // Inputs stamped on the old clock count as received now; without new ones they go stale.
  EXPECT_EQ(s.sample(10.6).status.rfind("hold: odometry stale", 0), 0u);
  // Fresh inputs on the new clock and a new trajectory: flown.
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 10.7);
  s.updateJoints(jointVector({0.75, -0.9}), 10.7);
  CoupledTrajectory back = makeMove(before.position, -0.5, 2.0);
  back.joints = PiecewisePolynomial({PolynomialSegment{2.0, Eigen::Matrix<double, 2, 1>(before.joints)}});
  back.yaw = PiecewisePolynomial({PolynomialSegment{2.0, Eigen::Matrix<double, 1, 1>(before.yaw)}});
  ASSERT_EQ(s.offerTrajectory(back, 6, 10.7, 10.7), "");
  EXPECT_TRUE(s.sample(10.8).tracking);
}
