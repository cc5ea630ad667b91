// The action server's helpers without roscore: the braking point of a cancel's stop plan, the
// measured end-effector and its direction error.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "am_planning/nodelets/planning/planning_action.h"

using namespace am_planning;
using namespace am_planning::ros_adapter;

TEST(BrakingOffset, IsTheStoppingDistanceAtTheLargestDecelerationTheAxisLimitsAllow) {
  const Eigen::Vector3d a_max(1.0, 2.0, 0.5);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_TRUE(brakingOffset(zero, zero, a_max).isZero());
  // Along one axis: v^2 / (2 a_max of that axis).
  EXPECT_NEAR(brakingOffset(Eigen::Vector3d(0.8, 0, 0), zero, a_max).x(), 0.8 * 0.8 / 2.0, 1e-12);
  EXPECT_NEAR(brakingOffset(Eigen::Vector3d(0, -0.8, 0), zero, a_max).y(), -0.8 * 0.8 / 4.0, 1e-12);
  // Still speeding up along v: longer by (1 + a_v / A); slowing down or sideways: unchanged.
  EXPECT_NEAR(brakingOffset(Eigen::Vector3d(0.8, 0, 0), Eigen::Vector3d(0.5, 0.3, 0), a_max).x(),
              0.8 * 0.8 / 2.0 * 1.5, 1e-12);
  EXPECT_NEAR(brakingOffset(Eigen::Vector3d(0.8, 0, 0), Eigen::Vector3d(-0.5, 0.3, 0), a_max).x(), 0.8 * 0.8 / 2.0,
              1e-12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d v(u(rng), u(rng), u(rng));
    const Eigen::Vector3d d = brakingOffset(v, zero, a_max);
    // Along v, and constant deceleration a = |v|^2 / (2 |d|) along v that meets the per-axis
    // limits with one of them active.
    EXPECT_NEAR(d.normalized().dot(v.normalized()), 1.0, 1e-12);
    const double a = v.squaredNorm() / (2.0 * d.norm());
    const Eigen::Vector3d decel = a * v.normalized();
    EXPECT_LE((decel.cwiseAbs() - a_max).maxCoeff(), 1e-9);
    EXPECT_NEAR((decel.cwiseAbs() - a_max).maxCoeff(), 0.0, 1e-9);
  }
}

TEST(BrakingEePosition, IsTheLevelBodyAtTheBrakingPointWithTheArmAsItIs) {
  RobotConfig robot;
  StartState s;
  s.position = Eigen::Vector3d(1.0, -2.0, 1.5);
  s.yaw = 0.7;
  s.joints = Eigen::Vector2d(1.1, -0.4);
  s.acceleration = Eigen::Vector3d(0.5, 0.0, 0.2);  // tilt now; at rest the body is level
  const Eigen::Vector3d a_max(1.0, 1.0, 1.0);
  const Eigen::Matrix3d level = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d arm = level * armForwardKinematics(robot, s.joints).endEffector();
  EXPECT_TRUE(brakingEePosition(s, robot, a_max, 1.0).isApprox(s.position + arm, 1e-12));
  s.velocity = Eigen::Vector3d(0.0, 0.6, 0.0);
  EXPECT_TRUE(brakingEePosition(s, robot, a_max, 1.0).isApprox(s.position + Eigen::Vector3d(0, 0.18, 0) + arm, 1e-12));
  EXPECT_TRUE(brakingEePosition(s, robot, a_max, 1.5).isApprox(s.position + Eigen::Vector3d(0, 0.27, 0) + arm, 1e-12));
}

TEST(MeasuredEndEffector, IsTheForwardKinematicsRotatedByTheMeasuredAttitude) {
  RobotConfig robot;
  MeasuredState m;
  m.position = Eigen::Vector3d(0.5, 0.2, 1.0);
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  m.joints = Eigen::Vector2d(M_PI / 2, 0.0);  // arm straight down
  Eigen::Vector3d p, d;
  measuredEndEffector(m, robot, &p, &d);
  const double down = 0.09 + 0.23 + 0.27;  // the default arm hanging straight down (d0 + d1 + d2)
  EXPECT_TRUE(p.isApprox(m.position - down * Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(d.isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
  m.joints = Eigen::Vector2d(0.0, 0.0);  // arm along body +x = world +y after the yaw
  measuredEndEffector(m, robot, &p, &d);
  EXPECT_TRUE(d.isApprox(Eigen::Vector3d::UnitY(), 1e-9));
}

TEST(DirectionErrorDeg, AngleForFixedExcessForRangeNoneForPositionOnly) {
  EeGoal g;
  g.mode = DirectionMode::kNone;
  EXPECT_EQ(directionErrorDeg(g, Eigen::Vector3d::UnitX()), -1.0);
  g.mode = DirectionMode::kFixed;
  g.direction = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(directionErrorDeg(g, Eigen::Vector3d(1, 1, 0).normalized()), 45.0, 1e-9);
  EXPECT_NEAR(directionErrorDeg(g, Eigen::Vector3d::UnitX()), 0.0, 1e-6);
  g.mode = DirectionMode::kRange;
  g.direction_min = Eigen::Vector3d(0.5, -0.2, -1.0);
  g.direction_max = Eigen::Vector3d(1.0, 0.2, 0.0);
  EXPECT_EQ(directionErrorDeg(g, Eigen::Vector3d(0.9, 0.0, -std::sqrt(1 - 0.81))), 0.0);
  const Eigen::Vector3d out = Eigen::Vector3d(0.8, 0.6, 0.0);  // y 0.4 beyond the range
  EXPECT_NEAR(directionErrorDeg(g, out), std::asin(0.4) * 180.0 / M_PI, 1e-9);
}
