// Round trip core CoupledTrajectory <-> am_msgs/CoupledTrajectory <-> wire bytes, no roscore.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <cmath>

#include "am_planning/ros/trajectory_conversions.h"

using namespace am_planning;

namespace {

/// Two segments, position degree 5, yaw 3, joints 3; the second joint's last segment is
/// stored with fewer coefficients to exercise the zero padding.
CoupledTrajectory makeTrajectory() {
  std::vector<PolynomialSegment> pos(2), yaw(2), jnt(2);
  const double durations[2] = {1.25, 0.8};
  for (int i = 0; i < 2; ++i) {
    pos[i].duration = yaw[i].duration = jnt[i].duration = durations[i];
    pos[i].coeffs = Eigen::MatrixXd(3, 6);
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < 6; ++k) pos[i].coeffs(d, k) = 0.1 * (i + 1) + 0.01 * d - 0.003 * k * k;
    yaw[i].coeffs = Eigen::MatrixXd(1, 4);
    yaw[i].coeffs << 0.2 * i, 0.05, -0.01, 0.002;
    jnt[i].coeffs = Eigen::MatrixXd(2, 4);
    jnt[i].coeffs << 0.6 + i, 0.1, -0.02, 0.003, -0.9, 0.05, 0.01, -0.001;
  }
  jnt[1].coeffs.conservativeResize(2, 3);  // degree 2 here, degree 3 elsewhere
  CoupledTrajectory t;
  t.position = PiecewisePolynomial(pos);
  t.yaw = PiecewisePolynomial(yaw);
  t.joints = PiecewisePolynomial(jnt);
  return t;
}

ros_conv::TrajectoryMsgInfo makeInfo() {
  ros_conv::TrajectoryMsgInfo info;
  info.frame_id = "map";
  info.start = ros::Time(1234, 500000000);
  info.plan_id = 7;
  info.joint_names = {"joint1", "joint2"};
  return info;
}

void expectSameSamples(const CoupledTrajectory& a, const CoupledTrajectory& b) {
  const RobotConfig robot;
  for (double t = -0.1; t <= a.duration() + 0.2; t += 0.05) {
    const CoupledState sa = a.sample(robot, t), sb = b.sample(robot, t);
    EXPECT_TRUE(sa.position.isApprox(sb.position, 1e-12)) << "t=" << t;
    EXPECT_TRUE((sa.velocity - sb.velocity).norm() < 1e-12) << "t=" << t;
    EXPECT_TRUE((sa.acceleration - sb.acceleration).norm() < 1e-12) << "t=" << t;
    EXPECT_NEAR(sa.yaw, sb.yaw, 1e-12);
    EXPECT_NEAR(sa.yaw_rate, sb.yaw_rate, 1e-12);
    EXPECT_TRUE((sa.joints - sb.joints).norm() < 1e-12) << "t=" << t;
    EXPECT_TRUE((sa.joint_rates - sb.joint_rates).norm() < 1e-12) << "t=" << t;
  }
}

}  // namespace

TEST(TrajectoryMsg, LayoutFollowsTheMessageDocumentation) {
  const CoupledTrajectory traj = makeTrajectory();
  const am_msgs::CoupledTrajectory msg = ros_conv::toMsg(traj, makeInfo());
  ASSERT_EQ(msg.durations.size(), 2u);
  EXPECT_EQ(msg.position_degree, 5);
  EXPECT_EQ(msg.yaw_degree, 3);
  EXPECT_EQ(msg.joint_degree, 3);
  ASSERT_EQ(msg.position_coeffs.size(), 2u * 3u * 6u);
  ASSERT_EQ(msg.yaw_coeffs.size(), 2u * 4u);
  ASSERT_EQ(msg.joint_coeffs.size(), 2u * 2u * 4u);
  // position_coeffs[(i * 3 + d) * 6 + k]
  const int i = 1, d = 2, k = 4;
  EXPECT_DOUBLE_EQ(msg.position_coeffs[(i * 3 + d) * 6 + k], traj.position.segments()[i].coeffs(d, k));
  EXPECT_DOUBLE_EQ(msg.yaw_coeffs[1 * 4 + 3], 0.002);
  // joint_coeffs[(i * 2 + j) * 4 + k]; the padded power is zero.
  EXPECT_DOUBLE_EQ(msg.joint_coeffs[(0 * 2 + 1) * 4 + 3], -0.001);
  EXPECT_DOUBLE_EQ(msg.joint_coeffs[(1 * 2 + 0) * 4 + 0], 1.6);
  EXPECT_DOUBLE_EQ(msg.joint_coeffs[(1 * 2 + 1) * 4 + 3], 0.0);
  EXPECT_EQ(msg.header.stamp, ros::Time(1234, 500000000));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.plan_id, 7u);
}

TEST(TrajectoryMsg, RoundTripThroughTheWire) {
  const CoupledTrajectory traj = makeTrajectory();
  const am_msgs::CoupledTrajectory msg = ros_conv::toMsg(traj, makeInfo());

  // Serialise as roscpp would on a TCP connection, then read it back.
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> buffer(n);
  ros::serialization::OStream os(buffer.data(), n);
  ros::serialization::serialize(os, msg);
  am_msgs::CoupledTrajectory wire;
  ros::serialization::IStream is(buffer.data(), n);
  ros::serialization::deserialize(is, wire);
  EXPECT_EQ(wire.durations, msg.durations);
  EXPECT_EQ(wire.position_coeffs, msg.position_coeffs);
  EXPECT_EQ(wire.joint_names, msg.joint_names);

  CoupledTrajectory back;
  std::string why;
  ASSERT_TRUE(ros_conv::fromMsg(wire, &back, &why)) << why;
  EXPECT_TRUE(why.empty());
  EXPECT_NEAR(back.duration(), 2.05, 1e-12);
  expectSameSamples(traj, back);
  const ros_conv::TrajectoryMsgInfo info = ros_conv::infoFromMsg(wire);
  EXPECT_EQ(info.start, ros::Time(1234, 500000000));
  EXPECT_EQ(info.plan_id, 7u);
  EXPECT_EQ(info.frame_id, "map");
  ASSERT_EQ(info.joint_names.size(), 2u);
  EXPECT_EQ(info.joint_names[1], "joint2");
}

TEST(TrajectoryMsg, MalformedMessagesAreRejectedWithAReason) {
  const am_msgs::CoupledTrajectory good = ros_conv::toMsg(makeTrajectory(), makeInfo());
  CoupledTrajectory out;
  std::string why;

  am_msgs::CoupledTrajectory m = good;
  m.durations.clear();
  m.position_coeffs.clear();
  m.yaw_coeffs.clear();
  m.joint_coeffs.clear();
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
  EXPECT_NE(why.find("no segments"), std::string::npos) << why;

  m = good;
  m.durations[1] = 0.0;
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
  EXPECT_NE(why.find("durations[1]"), std::string::npos) << why;

  m = good;
  m.durations[0] = std::nan("");
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));

  m = good;
  m.position_coeffs.pop_back();
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
  EXPECT_NE(why.find("position_coeffs"), std::string::npos) << why;

  m = good;
  m.joint_degree = 2;  // the array still holds degree-3 coefficients
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
  EXPECT_NE(why.find("joint_coeffs"), std::string::npos) << why;

  m = good;
  m.yaw_coeffs[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
  EXPECT_NE(why.find("not finite"), std::string::npos) << why;

  m = good;
  m.joint_names = {"only_one"};
  EXPECT_FALSE(ros_conv::fromMsg(m, &out, &why));
}

TEST(TrajectoryMsg, InconsistentCoreTrajectoriesThrow) {
  EXPECT_THROW(ros_conv::toMsg(CoupledTrajectory{}, makeInfo()), std::invalid_argument);
  CoupledTrajectory t = makeTrajectory();
  std::vector<PolynomialSegment> yaw = t.yaw.segments();
  yaw[0].duration += 0.1;
  t.yaw = PiecewisePolynomial(yaw);
  EXPECT_THROW(ros_conv::toMsg(t, makeInfo()), std::invalid_argument);
  t = makeTrajectory();
  std::vector<PolynomialSegment> jnt = t.joints.segments();
  for (auto& s : jnt) s.coeffs.conservativeResize(1, s.coeffs.cols());
  t.joints = PiecewisePolynomial(jnt);
  EXPECT_THROW(ros_conv::toMsg(t, makeInfo()), std::invalid_argument);
}
