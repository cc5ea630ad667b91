// Live tuning (issue 21): the envelope only tightens, the planner plans within the tighter
// limits, and the bridge's sampler judges new offers by the live envelope while the flown
// trajectory keeps streaming.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "am_planning/execution/setpoint_sampler.h"
#include "am_planning/planner/live_tuning.h"
#include "am_planning/safety/live_envelope.h"
#include "test_trajectories.h"

using namespace am_planning;

namespace {

SamplerConfig samplerConfig() {
  SamplerConfig c;
  c.guard.geofence_min = Eigen::Vector3d(-5, -5, -1);
  c.guard.geofence_max = Eigen::Vector3d(5, 5, 4);
  c.guard.v_max.setConstant(1.5);
  c.guard.a_max.setConstant(3.0);
  c.guard.yaw_rate_max = 1.0;
  c.guard.joint_rate_max.setConstant(1.0);
  c.guard.max_start_offset_m = 0.5;
  return c;
}

}  // namespace

TEST(LiveEnvelope, OnlyTighteningIsAccepted) {
  DynamicLimits loaded;  // 1.5 m/s, 1 m/s^2, 0.1 rad/s
  EXPECT_EQ(checkTightening(loaded, loaded), "");
  DynamicLimits live = loaded;
  live.v_max.x() = 0.5;
  live.yaw_rate_max = 0.05;
  EXPECT_EQ(checkTightening(loaded, live), "");
  live.a_max.z() = 1.2;
  const std::string why = checkTightening(loaded, live);
  EXPECT_NE(why.find("a_max_z"), std::string::npos) << why;
  EXPECT_NE(why.find("loosen"), std::string::npos) << why;
  live.a_max.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(checkTightening(loaded, live).find("a_max_z must be finite and > 0"), std::string::npos);
  live = loaded;
  live.v_max.y() = 0.0;
  EXPECT_NE(checkTightening(loaded, live).find("v_max_y"), std::string::npos);
  live = loaded;
  live.joint_rate_max(1) = 0.1;
  EXPECT_NE(checkTightening(loaded, live).find("joint_rate_max"), std::string::npos);
}

TEST(LiveTuning, AppliesWeightsAndMarginsWithinTheEnvelope) {
  PlannerConfig base;
  PlannerTuning t = tuningOf(base);
  EXPECT_DOUBLE_EQ(t.weight_time, base.weights.time);
  t.weight_time = 3.0;
  t.weight_jerk = 1.0;
  t.safety_margin_m = 0.05;
  t.max_solve_time_s = 0.5;
  DynamicLimits envelope = base.limits;
  envelope.v_max = Eigen::Vector3d(0.4, 2.0, 1.0);
  envelope.yaw_rate_max = 0.05;
  std::string why;
  const PlannerConfig c = tunedConfig(base, t, envelope, &why);
  EXPECT_EQ(why, "");
  EXPECT_DOUBLE_EQ(c.weights.time, 3.0);
  EXPECT_DOUBLE_EQ(c.weights.jerk, 1.0);
  EXPECT_DOUBLE_EQ(c.safety_margin, 0.05);
  EXPECT_DOUBLE_EQ(c.max_solve_time_s, 0.5);
  // The tighter of the planner's own limits and the envelope, per axis.
  EXPECT_TRUE(c.limits.v_max.isApprox(Eigen::Vector3d(0.4, base.limits.v_max.y(), 1.0)));
  EXPECT_DOUBLE_EQ(c.limits.yaw_rate_max, 0.05);
  EXPECT_TRUE(c.limits.a_max.isApprox(base.limits.a_max));
  // What the planner's validation rejects is reported.
  t.weight_time = 0.0;
  tunedConfig(base, t, envelope, &why);
  EXPECT_NE(why.find("time"), std::string::npos) << why;
  t.weight_time = 1.0;
  t.safety_margin_m = -0.1;
  tunedConfig(base, t, envelope, &why);
  EXPECT_NE(why.find("safety_margin"), std::string::npos) << why;
}

TEST(LiveEnvelope, NewOffersAreJudgedByTheLiveEnvelopeTheFlownOneStreamsOn) {
  SetpointSampler s{samplerConfig()};
  s.updateOdometry({-1, 0, 0.6}, 0.0, 9.95);
  s.updateJoints(jointVector({0.6, -0.9}), 9.95);
  // Peak speed of a quintic rest-to-rest move: 1.875 D / T = 0.94 m/s.
  ASSERT_EQ(s.offerTrajectory(moveX({-1, 0, 0.6}, 1.0, 2.0), 1, 10.0, 10.0), "");
  ASSERT_TRUE(s.sample(10.0).tracking);

  DynamicLimits live = s.loadedLimits();
  live.v_max.x() = 0.5;
  ASSERT_EQ(s.setLiveLimits(live), "");
  EXPECT_DOUBLE_EQ(s.liveLimits().v_max.x(), 0.5);
  // The trajectory being flown is not re-judged: it streams on to its end.
  for (double t = 10.02; t < 11.99; t += 0.02) {
    s.updateOdometry(s.sample(t).position, 0.0, t);
    s.updateJoints(jointVector({0.6, -0.9}), t);
    ASSERT_TRUE(s.sample(t).tracking) << "at t = " << t;
  }
  // A new offer as fast is refused; one within the live envelope is accepted.
  const Eigen::Vector3d here = s.sample(12.0).position;
  const std::string why = s.offerTrajectory(moveX(here, 1.0, 2.0), 2, 12.1, 12.0);
  EXPECT_NE(why, "");
  EXPECT_EQ(s.offerTrajectory(moveX(here, 1.0, 4.0), 3, 12.1, 12.0), "");  // 0.47 m/s

  // Loosening beyond the loaded limits is refused; the live envelope stays.
  live.v_max.x() = 2.0;
  EXPECT_NE(s.setLiveLimits(live).find("loosen"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.liveLimits().v_max.x(), 0.5);
  // Back up to the loaded limit is fine.
  live.v_max.x() = 1.5;
  EXPECT_EQ(s.setLiveLimits(live), "");
}
