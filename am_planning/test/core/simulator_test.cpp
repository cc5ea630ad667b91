#include <gtest/gtest.h>

#include <cmath>

#include "am_planning/sim/simulator.h"

using namespace am_planning;

namespace {

/// Reference of a rest-to-rest quintic move along +x by `dist` in T (s) from x0.
struct Quintic {
  double x0, dist, T;
  double r(double t) const { return std::clamp(t / T, 0.0, 1.0); }
  double p(double t) const { const double s = r(t); return x0 + dist * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5)); }
  double v(double t) const { const double s = r(t); return (t < 0 || t > T) ? 0.0 : dist / T * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4)); }
  double a(double t) const { const double s = r(t); return (t < 0 || t > T) ? 0.0 : dist / (T * T) * (60 * s - 180 * s * s + 120 * std::pow(s, 3)); }
};

MultirotorSetpoint full(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a, double yaw) {
  MultirotorSetpoint sp;
  sp.use_position = sp.use_velocity = sp.use_acceleration = sp.use_yaw = sp.use_yaw_rate = true;
  sp.position = p;
  sp.velocity = v;
  sp.acceleration = a;
  sp.yaw = yaw;
  return sp;
}

}  // namespace

TEST(Simulator, HoversAtTheInitialPoseWithoutSetpoints) {
  Simulator sim{SimulatorConfig{}};
  for (double t = 0.01; t <= 5.0; t += 0.01) sim.advance(t);
  EXPECT_LT((sim.state().position - Eigen::Vector3d(-1.0, 0.0, 0.6)).norm(), 1e-3);
  EXPECT_FALSE(sim.state().offboard);
  EXPECT_NEAR(sim.state().thrust, sim.mass() * kGravity, 1e-3);
  EXPECT_NEAR(sim.mass(), 2.58 + 0.35, 1e-12);
  EXPECT_TRUE(sim.state().joints.isApprox(Eigen::Vector2d(0.6, -0.9)));
}

TEST(Simulator, OffboardNeedsMoreThanTwoHertz) {
  Simulator sim{SimulatorConfig{}};
  const MultirotorSetpoint sp = full({-1, 0, 0.6}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  for (double t = 0.0; t < 2.0; t += 0.5) {  // exactly 2 Hz: not enough
    sim.commandMultirotor(sp, t);
    sim.advance(t + 0.5 - 1e-6);
  }
  EXPECT_FALSE(sim.state().offboard);
  for (double t = 2.0; t < 3.0; t += 0.1) {
    sim.commandMultirotor(sp, t);
    sim.advance(t + 0.1 - 1e-6);
  }
  EXPECT_TRUE(sim.state().offboard);
  for (double t = 3.0; t <= 5.0; t += 0.01) sim.advance(t);  // stream stopped
  EXPECT_FALSE(sim.state().offboard);
}

TEST(Simulator, AClockJumpingBackShiftsItsTimesAndThePilotOverrideHolds) {
  Simulator sim{SimulatorConfig{}};
  const MultirotorSetpoint sp = full({-1, 0, 0.6}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  for (double t = 100.0; t < 102.0; t += 0.02) {
    sim.commandMultirotor(sp, t);
    sim.advance(t);
  }
  ASSERT_TRUE(sim.state().offboard);
  for (double t = 10.0; t < 11.0; t += 0.02) {  // the clock restarts at 10 s; the stream goes on
    sim.commandMultirotor(sp, t);
    sim.advance(t);
  }
  EXPECT_NEAR(sim.state().time, 11.0, 0.03);
  EXPECT_TRUE(sim.state().offboard);
  EXPECT_LT((sim.state().position - Eigen::Vector3d(-1.0, 0.0, 0.6)).norm(), 1e-3);
  // A pilot takes over: out of OFFBOARD although setpoints keep arriving; it holds there.
  sim.setPilotOverride(true);
  MultirotorSetpoint away = sp;
  away.position.x() = 0.0;
  for (double t = 11.0; t < 13.0; t += 0.02) {
    sim.commandMultirotor(away, t);
    sim.advance(t);
  }
  EXPECT_FALSE(sim.state().offboard);
  EXPECT_LT((sim.state().position - Eigen::Vector3d(-1.0, 0.0, 0.6)).norm(), 1e-2);
  sim.setPilotOverride(false);
  for (double t = 13.0; t < 14.0; t += 0.02) {
    sim.commandMultirotor(away, t);
    sim.advance(t);
  }
  EXPECT_TRUE(sim.state().offboard);
}

TEST(Simulator, TracksAMoveWithARealisticLag) {
  Simulator sim{SimulatorConfig{}};
  const Quintic q{-1.0, 1.5, 3.0};
  const double dt = 0.02;
  double max_err = 0.0;
  std::vector<double> ts, xs;
  for (double t = 0.0; t < q.T + 3.0; t += dt) {
    sim.commandMultirotor(full({q.p(t), 0, 0.6}, {q.v(t), 0, 0}, {q.a(t), 0, 0}, 0.3 * q.r(t)), t);
    sim.advance(t + dt);
    ts.push_back(t + dt);
    xs.push_back(sim.state().position.x());
    max_err = std::max(max_err, std::abs(sim.state().position.x() - q.p(t + dt)));
  }
  // Settles on the goal, never far from the reference, and lags it by a realistic delay.
  EXPECT_NEAR(sim.state().position.x(), 0.5, 0.01);
  EXPECT_NEAR(sim.state().position.z(), 0.6, 0.01);
  EXPECT_NEAR(sim.state().yaw, 0.3, 0.01);
  EXPECT_LT(max_err, 0.15);
  double best_delay = 0.0, best = 1e9;
  for (double d = 0.0; d <= 0.5; d += 0.01) {
    double e = 0.0;
    for (std::size_t i = 0; i < ts.size(); ++i) e += std::pow(xs[i] - q.p(ts[i] - d), 2);
    if (e < best) best = e, best_delay = d;
  }
  RecordProperty("tracking_delay_s", std::to_string(best_delay));
  std::printf("tracking delay %.2f s, max error %.3f m\n", best_delay, max_err);
  EXPECT_GE(best_delay, 0.05);
  EXPECT_LE(best_delay, 0.25);
  // Tilted while accelerating: the thrust axis leans towards +x.
}

TEST(Simulator, ServosAreRateLimitedAndStayInsideTheirLimits) {
  SimulatorConfig cfg;
  Simulator sim{cfg};
  JointCommand cmd;
  cmd.times = std::vector<double>{0.02, 0.04};
  cmd.positions = {Eigen::Vector2d(3.5, -0.9), Eigen::Vector2d(3.5, -0.9)};  // beyond joint_max(0) = 3.14
  ASSERT_EQ(sim.commandJoints(cmd, 0.0), Simulator::JointCommandResult::kAccepted);
  for (double t = 0.01; t <= 0.5 + 1e-9; t += 0.01) sim.advance(t);
  // 0.5 s at 3 rad/s at most: from 0.6 to at most 2.1.
  EXPECT_LE(sim.state().joints(0), 0.6 + 3.0 * 0.5 + 1e-9);
  EXPECT_GT(sim.state().joints(0), 0.6 + 3.0 * 0.4);
  for (double t = 0.5; t <= 2.0; t += 0.01) sim.advance(t);
  EXPECT_NEAR(sim.state().joints(0), 3.14, 1e-9);
  EXPECT_NEAR(sim.state().joints(1), -0.9, 1e-9);
  JointCommand bad;
  bad.times = std::vector<double>{0.04, 0.02};
  bad.positions = {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0)};
  EXPECT_EQ(sim.commandJoints(bad, 2.0), Simulator::JointCommandResult::kMalformed);
}

TEST(Simulator, JointTrajectoriesArrivingWhileOneRunsAreDropped) {
  Simulator sim{SimulatorConfig{}};
  JointCommand cmd;
  cmd.times = std::vector<double>{0.02, 0.04};
  cmd.positions = {Eigen::Vector2d(0.62, -0.9), Eigen::Vector2d(0.64, -0.9)};
  using R = Simulator::JointCommandResult;
  EXPECT_EQ(sim.commandJoints(cmd, 1.00), R::kAccepted);
  EXPECT_EQ(sim.commandJoints(cmd, 1.02), R::kDroppedWhileMoving);
  EXPECT_EQ(sim.commandJoints(cmd, 1.04), R::kAccepted);
  // Streamed every 20 ms as the bridge does (2 points, 15 ms apart): every other one runs,
  // robustly (10 ms margins both ways), and the arm follows a steady ramp.
  Simulator ramp{SimulatorConfig{}};
  const double rate = 0.5;  // rad/s
  int accepted = 0;
  double q_at_1_6 = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.02 * k;
    JointCommand c;
    c.times = std::vector<double>{0.015, 0.03};
    c.positions = {Eigen::Vector2d(0.6 + rate * (t + 0.015), -0.9), Eigen::Vector2d(0.6 + rate * (t + 0.03), -0.9)};
    c.velocities = {Eigen::Vector2d(rate, 0), Eigen::Vector2d(rate, 0)};
    accepted += ramp.commandJoints(c, t) == R::kAccepted;
    ramp.advance(t + 0.02);
    if (k == 79) q_at_1_6 = ramp.state().joints(0);
  }
  EXPECT_EQ(accepted, 50);
  EXPECT_NEAR(ramp.state().joints(0), 0.6 + rate * 2.0, 0.03);
  EXPECT_NEAR((ramp.state().joints(0) - q_at_1_6) / 0.4, rate, 0.05);  // mean rate over the last 0.4 s
}

TEST(Simulator, PositionOnlySetpointsAreReachedWithBoundedSpeed) {
  Simulator sim{SimulatorConfig{}};
  MultirotorSetpoint sp;  // position + yaw only (setpoint_position)
  sp.position = {1.0, 1.0, 1.5};
  sp.yaw = 1.0;
  double max_speed = 0.0;
  for (double t = 0.0; t < 8.0; t += 0.02) {
    sim.commandMultirotor(sp, t);
    sim.advance(t + 0.02);
    max_speed = std::max(max_speed, sim.state().velocity.norm());
  }
  EXPECT_LT((sim.state().position - sp.position).norm(), 0.02);
  EXPECT_NEAR(sim.state().yaw, 1.0, 0.01);
  EXPECT_LT(max_speed, 3.0 + 0.3);
}

TEST(Simulator, ValidatesItsConfig) {
  SimulatorConfig cfg;
  EXPECT_EQ(cfg.validate(), "");
  cfg.physics_dt = 0.1;
  cfg.initial_joints(0) = 0.1;
  const std::string why = cfg.validate();
  EXPECT_NE(why.find("physics_dt"), std::string::npos);
  EXPECT_NE(why.find("initial_joints[0]"), std::string::npos);
}
