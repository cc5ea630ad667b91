#include <gtest/gtest.h>

#include "am_planning/setpoint_sampler.h"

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

}  // namespace

TEST(SetpointSampler, NothingToHoldBeforeOdometry) {
  SetpointSampler s{SamplerConfig{}};
  const Setpoint sp = s.sample(10.0);
  EXPECT_FALSE(sp.valid);
  EXPECT_EQ(sp.status, "hold: no odometry yet");
  EXPECT_NE(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 10.0, 10.0), "");
}

TEST(SetpointSampler, HoldsTheFirstOdometryPoseThenTracksThenHoldsTheEnd) {
  SetpointSampler s{SamplerConfig{}};
  s.updateOdometry({-1, 0, 0.6}, 0.1, 9.95);
  s.updateJoints({0.6, -0.9}, 9.95);
  s.updateOdometry({-0.98, 0.01, 0.61}, 0.12, 9.99);  // later odometry does not move the hold pose
  Setpoint sp = s.sample(10.0);
  ASSERT_TRUE(sp.valid);
  EXPECT_FALSE(sp.tracking);
  EXPECT_EQ(sp.status, "hold: no trajectory yet");
  EXPECT_TRUE(sp.position.isApprox(Eigen::Vector3d(-1, 0, 0.6)));
  EXPECT_DOUBLE_EQ(sp.yaw, 0.1);
  EXPECT_TRUE(sp.has_joints);
  EXPECT_TRUE(sp.velocity.isZero());

  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 4, 10.1, 10.0), "");
  sp = s.sample(10.05);  // before its start: still the hold
  EXPECT_FALSE(sp.tracking);
  EXPECT_EQ(sp.status, "hold: waiting for plan 4 to start");
  EXPECT_NEAR(sp.position.x(), -1.0, 1e-12);

  s.updateOdometry({-0.5, 0, 0.6}, 0.1, 11.1);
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
  sp = s.sample(12.2);  // past the end: hold the final state
  EXPECT_FALSE(sp.tracking);
  EXPECT_TRUE(sp.valid);
  EXPECT_EQ(sp.status, "hold: trajectory of plan 4 finished");
  EXPECT_NEAR(sp.position.x(), 0.0, 1e-9);
  EXPECT_NEAR(sp.joints(0), 0.9, 1e-9);
  EXPECT_TRUE(sp.velocity.isZero());
  ASSERT_TRUE(s.jointsAt(13.0, &jp));
  EXPECT_NEAR(jp.position(0), 0.9, 1e-9);
  EXPECT_TRUE(jp.velocity.isZero());
}

TEST(SetpointSampler, RefusesTrajectoriesStartingTooLongAgoOrFarAway) {
  SamplerConfig cfg;
  cfg.max_start_lag_s = 0.3;
  SetpointSampler s{cfg};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 20.0);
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
  SetpointSampler s{SamplerConfig{}};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 30.0);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 30.0, 30.0), "");
  EXPECT_TRUE(s.sample(30.5).tracking);
  // Replan at 30.5 starting at 31.0 from where plan 1 is then (x = -0.5), going further.
  s.updateOdometry({-0.8, 0, 0.6}, 0.0, 30.5);
  ASSERT_EQ(s.offerTrajectory(makeMove({-0.5, 0, 0.6}, 1.0, 2.0), 2, 31.0, 30.5), "");
  Setpoint sp = s.sample(30.8);  // still plan 1
  EXPECT_EQ(sp.plan_id, 1u);
  EXPECT_EQ(sp.status, "tracking plan 1 (T = 2.00 s), plan 2 queued");
  s.updateOdometry({-0.5, 0, 0.6}, 0.0, 31.0);
  sp = s.sample(31.0);
  EXPECT_EQ(sp.plan_id, 2u);
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
  // A replan that would jump the command is refused.
  const std::string jump = s.offerTrajectory(makeMove({0.5, 0, 0.6}, 1.0, 2.0), 3, 31.2, 31.0);
  EXPECT_NE(jump.find("from the commanded position"), std::string::npos) << jump;
}

TEST(SetpointSampler, RefusesJointLimitViolations) {
  SamplerConfig cfg;
  cfg.joint_max(0) = 0.8;  // the move goes to 0.9
  SetpointSampler s{cfg};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 5.0);
  const std::string why = s.offerTrajectory(makeMove({-1, 0, 0.6}, 1.0, 2.0), 1, 5.0, 5.0);
  EXPECT_NE(why.find("joint 1"), std::string::npos) << why;
}

TEST(SetpointSampler, StaleOdometryAbandonsTheTrajectoryAndHolds) {
  SetpointSampler s{SamplerConfig{}};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 5.0);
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
  sp = s.sample(6.1);  // odometry back: still holding, reason kept
  EXPECT_FALSE(sp.tracking);
  EXPECT_NE(sp.status.find("abandoned"), std::string::npos) << sp.status;
  EXPECT_NEAR(sp.position.x(), -0.5, 1e-9);
}

TEST(SetpointSampler, OutsideOffboardTheHoldFollowsTheVehicle) {
  SetpointSampler s{SamplerConfig{}};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 1.0);
  EXPECT_NEAR(s.sample(1.0).position.z(), 0.6, 1e-12);  // no mode known: first odometry
  s.updateFcuMode(false);
  s.updateOdometry({-1, 0, 1.4}, 0.2, 2.0);  // the pilot climbs in POSCTL
  Setpoint sp = s.sample(2.0);
  EXPECT_EQ(sp.status, "hold: FCU not in OFFBOARD, following the odometry");
  EXPECT_NEAR(sp.position.z(), 1.4, 1e-12);
  EXPECT_NEAR(sp.yaw, 0.2, 1e-12);
  EXPECT_EQ(s.offerTrajectory(makeMove({-1, 0, 1.4}, 1.0, 2.0), 1, 2.0, 2.0), "FCU not in OFFBOARD");
  s.updateFcuMode(true);  // OFFBOARD engaged: hold where it is
  s.updateOdometry({-1, 0, 1.45}, 0.2, 2.1);
  sp = s.sample(2.1);
  EXPECT_NEAR(sp.position.z(), 1.4, 1e-12);
  ASSERT_EQ(s.offerTrajectory(makeMove({-1, 0, 1.4}, 1.0, 2.0), 2, 2.1, 2.1), "");
  EXPECT_TRUE(s.sample(2.5).tracking);
  s.updateFcuMode(false);  // pilot takes over mid-flight
  s.updateOdometry({-0.9, 0, 1.4}, 0.2, 2.6);
  sp = s.sample(2.6);
  EXPECT_FALSE(sp.tracking);
  EXPECT_NE(sp.status.find("plan 2 abandoned"), std::string::npos) << sp.status;
  EXPECT_NEAR(sp.position.x(), -0.9, 1e-12);
  s.updateFcuMode(true);
  EXPECT_FALSE(s.sample(2.7).tracking);  // not resumed
}

TEST(SetpointSampler, ValidatesItsConfig) {
  SamplerConfig cfg;
  EXPECT_EQ(cfg.validate(), "");
  cfg.odom_timeout_s = 0.0;
  cfg.joint_min(1) = 2.0;
  const std::string why = cfg.validate();
  EXPECT_NE(why.find("odom_timeout_s"), std::string::npos);
  EXPECT_NE(why.find("joint_min[1]"), std::string::npos);
}
