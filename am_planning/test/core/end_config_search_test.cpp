// The numeric end configuration of an N-joint arm (issue 22): over 100 random reachable goals
// (the direction of random in-limit configurations) per arm, >= 95 % are found, each within
// the joint limits, on the direction, with the body where the end effector meets the goal;
// direction ranges are honoured; an unreachable direction is refused with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "am_planning/planner/end_config_search.h"

using namespace am_planning;

namespace {

/// Appends a revolute joint `length` m along the previous joint frame's x (the first: `origin`).
void addJoint(ArmChain* c, const std::string& name, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double lo,
              double hi) {
  ChainJoint j;
  j.name = name;
  j.T_prev_joint.translation() = origin;
  j.axis = axis.normalized();
  j.lower = lo;
  j.upper = hi;
  j.velocity = 1.0;
  c->joints.push_back(j);
}

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(), kZ = Eigen::Vector3d::UnitZ();

ArmChain tip(ArmChain c, double length) {
  c.T_last_tip.translation() = Eigen::Vector3d(length, 0.0, 0.0);
  return c;
}

/// The shipped pitch-pitch arm (config/robot.yaml's geometry and limits).
ArmChain shippedArm() {
  ArmChain c;
  addJoint(&c, "joint1", {0, 0, -0.09}, kY, 0.40, 3.14);
  addJoint(&c, "joint2", {0.23, 0, 0}, kY, -1.0, 1.57);
  return tip(c, 0.27);
}
ArmChain planar3() {
  ArmChain c;
  addJoint(&c, "p1", {0, 0, -0.09}, kY, 0.2, 3.0);
  addJoint(&c, "p2", {0.2, 0, 0}, kY, -1.5, 1.5);
  addJoint(&c, "p3", {0.15, 0, 0}, kY, -1.5, 1.5);
  return tip(c, 0.1);
}
ArmChain wrist2() {  // pitch, pitch and a wrist roll about the forearm
  ArmChain c;
  addJoint(&c, "p1", {0, 0, -0.09}, kY, 0.4, 3.14);
  addJoint(&c, "p2", {0.23, 0, 0}, kY, -1.0, 1.57);
  addJoint(&c, "roll", {0.2, 0, 0}, kX, -3.0, 3.0);
  return tip(c, 0.07);
}
ArmChain five() {  // yaw, pitch, pitch, roll, pitch
  ArmChain c;
  addJoint(&c, "yaw", {0.05, 0, -0.08}, kZ, -2.5, 2.5);
  addJoint(&c, "p1", {0, 0, -0.05}, kY, -0.5, 2.5);
  addJoint(&c, "p2", {0.25, 0, 0}, kY, -2.0, 2.0);
  addJoint(&c, "roll", {0.2, 0, 0}, kX, -2.5, 2.5);
  addJoint(&c, "p3", {0.05, 0, 0}, kY, -1.8, 1.8);
  return tip(c, 0.08);
}

Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, kZ).toRotationMatrix(); }

/// Found / tried over 100 goals from random in-limit configurations; every found result checked.
int foundOf100(const ArmChain& chain, DirectionMode mode) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int found = 0;
  for (int k = 0; k < 100; ++k) {
    const double yaw = M_PI * (2.0 * u01(rng) - 1.0);
    Eigen::VectorXd q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) q(i) = chain.joints[i].lower + u01(rng) * (chain.joints[i].upper - chain.joints[i].lower);
    const ChainPoints p = chain.evaluate(q);
    EeGoal goal;
    goal.position = Eigen::Vector3d(3.0 * u01(rng), 2.0 * u01(rng), 1.0 + u01(rng));
    goal.mode = mode;
    goal.direction = rotZ(yaw) * p.approach;
    goal.direction_min = goal.direction.array() - 0.1;
    goal.direction_max = goal.direction.array() + 0.1;
    const double hint = M_PI * (2.0 * u01(rng) - 1.0);
    const EndConfigResult r = searchEndConfiguration(chain, goal, hint);
    if (!r.found) continue;
    ++found;
    for (int i = 0; i < chain.dof(); ++i) {
      EXPECT_GE(r.joints(i), chain.joints[i].lower - 1e-12);
      EXPECT_LE(r.joints(i), chain.joints[i].upper + 1e-12);
    }
    const ChainPoints at = chain.evaluate(r.joints);
    const Eigen::Vector3d a = rotZ(r.yaw) * at.approach;
    if (mode == DirectionMode::kFixed) {
      EXPECT_LT((a - goal.direction).norm(), 1e-6);
    } else if (mode == DirectionMode::kRange) {
      EXPECT_TRUE((a.array() <= goal.direction_max.array() + 1e-7).all());
      EXPECT_TRUE((a.array() >= goal.direction_min.array() - 1e-7).all());
    }
    EXPECT_LT((r.body_position + rotZ(r.yaw) * at.points.back() - goal.position).norm(), 1e-9);
    EXPECT_LE(std::abs(r.yaw - hint), M_PI + 1e-9);
  }
  return found;
}

}  // namespace

TEST(EndConfigSearch, FindsNinetyFivePercentOfReachableFixedDirections) {
  EXPECT_GE(foundOf100(shippedArm(), DirectionMode::kFixed), 95);
  EXPECT_GE(foundOf100(planar3(), DirectionMode::kFixed), 95);
  EXPECT_GE(foundOf100(wrist2(), DirectionMode::kFixed), 95);
  EXPECT_GE(foundOf100(five(), DirectionMode::kFixed), 95);
}

TEST(EndConfigSearch, HonoursDirectionRangesAndPositionOnlyGoals) {
  EXPECT_GE(foundOf100(planar3(), DirectionMode::kRange), 95);
  EXPECT_GE(foundOf100(five(), DirectionMode::kRange), 95);
  EXPECT_EQ(foundOf100(shippedArm(), DirectionMode::kNone), 100);
}

TEST(EndConfigSearch, PrefersTheMiddleOfTheLimitsForAPositionOnlyGoal) {
  EeGoal goal;
  goal.position = Eigen::Vector3d(1.0, 0.0, 1.0);
  const ArmChain chain = planar3();
  const EndConfigResult r = searchEndConfiguration(chain, goal, 0.3);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_NEAR(r.yaw, 0.3, 1e-6);
  for (int i = 0; i < chain.dof(); ++i) EXPECT_NEAR(r.joints(i), 0.5 * (chain.joints[i].lower + chain.joints[i].upper), 1e-6);
}

TEST(EndConfigSearch, AnUnreachableDirectionIsRefusedWithAReason) {
  ArmChain chain;
  addJoint(&chain, "pitch", {0, 0, -0.09}, kY, 0.0, 0.5);  // approach at most 0.5 rad below the horizon
  chain = tip(chain, 0.3);
  EeGoal goal;
  goal.mode = DirectionMode::kFixed;
  goal.direction = kZ;  // straight up
  const EndConfigResult r = searchEndConfiguration(chain, goal, 0.0);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("no configuration within the joint limits"), std::string::npos) << r.reason;
  EndConfigSearchConfig bad;
  bad.restarts = 0;
  EXPECT_NE(searchEndConfiguration(chain, goal, 0.0, bad).reason.find("restarts"), std::string::npos);
  EXPECT_FALSE(searchEndConfiguration(chain, goal, NAN).found);
}
