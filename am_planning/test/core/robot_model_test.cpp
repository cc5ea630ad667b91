#include <gtest/gtest.h>

#include <cmath>

#include "am_planning/model/robot_model.h"
#include "am_planning/trajectory/coupled_trajectory.h"

using namespace am_planning;

TEST(RobotModel, EndEffectorHandValue) {
  const RobotConfig robot;
  const ChainPoints k = armForwardKinematics(robot, Eigen::Vector2d(0.6, -0.9));
  EXPECT_NEAR(k.endEffector().x(), 0.4478, 1e-4);
  EXPECT_NEAR(k.endEffector().y(), 0.0, 1e-12);
  EXPECT_NEAR(k.endEffector().z(), -0.1401, 1e-4);
  EXPECT_NEAR(k.approach.norm(), 1.0, 1e-12);
}

TEST(RobotModel, HangingArmPointsDown) {
  const RobotConfig robot;
  const ChainPoints k = armForwardKinematics(robot, Eigen::Vector2d(M_PI / 2, 0.0));
  EXPECT_NEAR(k.endEffector().x(), 0.0, 1e-12);
  EXPECT_NEAR(k.endEffector().z(), -(0.09 + 0.23 + 0.27), 1e-12);
}

TEST(RobotModel, HoverAttitudeIsYawRotation) {
  const Eigen::Matrix3d R = attitudeFromFlatOutputs(Eigen::Vector3d::Zero(), 0.7);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(R.isApprox(expected, 1e-12));
}

TEST(RobotModel, ThrustAxisFollowsAcceleration) {
  const Eigen::Vector3d acc(1.0, 0.0, 0.0);
  const Eigen::Matrix3d R = attitudeFromFlatOutputs(acc, 0.0);
  const Eigen::Vector3d expected_z = (acc + Eigen::Vector3d(0, 0, kGravity)).normalized();
  EXPECT_TRUE(R.col(2).isApprox(expected_z, 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(PiecewisePolynomial, EvaluatesValueAndDerivatives) {
  PolynomialSegment a{2.0, Eigen::MatrixXd(1, 3)};
  a.coeffs << 1.0, 2.0, 3.0;  // 1 + 2t + 3t^2
  PolynomialSegment b{1.0, Eigen::MatrixXd(1, 2)};
  b.coeffs << 17.0, 14.0;
  const PiecewisePolynomial p({a, b});
  EXPECT_DOUBLE_EQ(p.duration(), 3.0);
  EXPECT_DOUBLE_EQ(p.evaluate(1.0)(0), 6.0);
  EXPECT_DOUBLE_EQ(p.evaluate(1.0, 1)(0), 8.0);
  EXPECT_DOUBLE_EQ(p.evaluate(1.0, 2)(0), 6.0);
  EXPECT_DOUBLE_EQ(p.evaluate(2.5)(0), 17.0 + 7.0);
  EXPECT_DOUBLE_EQ(p.evaluate(10.0)(0), 31.0);   // holds the end value
  EXPECT_DOUBLE_EQ(p.evaluate(10.0, 1)(0), 0.0);  // and stands still
}
