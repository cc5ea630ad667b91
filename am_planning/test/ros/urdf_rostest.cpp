// rostest client of test/urdf_model.test: the URDF on the parameter server (robot_description,
// config/robot.urdf with the sensor mounts of am_bringup/scripts/robot_urdf.py) against the
// planner's robot model.
//  1. The joints: joint1 and joint2 revolute about body +y with the limits robot.yaml's arm has
//     and planning.yaml's joint_rate_max; a rotor at every robot.yaml body vertex.
//  2. robot_state_publisher's TF base_link -> elbow_link / end_effector from published joint
//     states equals armForwardKinematics (position, and the end-effector x axis = approach)
//     within 1 mm at joint angles across the limits.
//  3. The planner's URDF reader (io/urdf_chain.h) gives robot.yaml's arm (the pitch-pitch form).
// robot.yaml is read with the planner's own reader (am_planning::io::loadRobotConfig).
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>
#include <urdf/model.h>

#include <optional>

#include <string>
#include <vector>

#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/urdf_chain.h"
#include "am_planning/model/robot_model.h"

namespace {

constexpr double kTol = 1e-3;  // m, and rad-ish for unit vectors

am_planning::RobotConfig robot;
std::vector<double> joint_rate_max;
std::string joint_state_topic;
tf2_ros::Buffer* tf_buffer = nullptr;

urdf::Model loadUrdf() {
  std::string xml;
  EXPECT_TRUE(ros::param::get("/robot_description", xml)) << "no /robot_description";
  urdf::Model model;
  EXPECT_TRUE(model.initString(xml)) << "robot_description does not parse as URDF";
  return model;
}

TEST(Urdf, JointsAndLimitsMatchRobotYaml) {
  const urdf::Model model = loadUrdf();
  ASSERT_EQ(joint_rate_max.size(), 2u);
  const char* names[2] = {"joint1", "joint2"};
  const char* children[2] = {"shoulder_link", "elbow_link"};
  for (int j = 0; j < 2; ++j) {
    SCOPED_TRACE(names[j]);
    const auto joint = model.getJoint(names[j]);
    ASSERT_TRUE(joint) << "no joint " << names[j];
    EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE);
    EXPECT_EQ(joint->child_link_name, children[j]);
    EXPECT_NEAR(joint->axis.x, 0.0, 1e-12);
    EXPECT_NEAR(joint->axis.y, 1.0, 1e-12);
    EXPECT_NEAR(joint->axis.z, 0.0, 1e-12);
    ASSERT_TRUE(joint->limits);
    EXPECT_DOUBLE_EQ(joint->limits->lower, robot.jointMin()(j));
    EXPECT_DOUBLE_EQ(joint->limits->upper, robot.jointMax()(j));
    EXPECT_DOUBLE_EQ(joint->limits->velocity, joint_rate_max[j]);
  }
  // Every other joint is fixed: the arm has exactly two degrees of freedom.
  for (const auto& kv : model.joints_) {
    if (kv.first != names[0] && kv.first != names[1]) {
      EXPECT_EQ(kv.second->type, urdf::Joint::FIXED) << kv.first;
    }
  }
  ASSERT_TRUE(model.getLink("end_effector"));
  EXPECT_EQ(model.getRoot()->name, "base_link");
}

// The planner's own URDF reader (issue 22) on the same robot_description gives robot.yaml's arm.
TEST(Urdf, TheChainReaderGivesRobotYamlsArm) {
  std::string xml;
  ASSERT_TRUE(ros::param::get("/robot_description", xml));
  const am_planning::io::UrdfChainResult chain = am_planning::io::armChainFromUrdf(xml, "base_link", "end_effector");
  ASSERT_TRUE(chain.ok()) << chain.error;
  std::string why;
  const std::optional<am_planning::PitchPitchArm> mapped = am_planning::asPitchPitch(chain.chain, &why);
  const std::optional<am_planning::PitchPitchArm> yaml = am_planning::asPitchPitch(robot.arm);
  ASSERT_TRUE(mapped) << why;
  ASSERT_TRUE(yaml);
  EXPECT_NEAR(mapped->shoulder_offset, yaml->shoulder_offset, 1e-12);
  EXPECT_NEAR(mapped->link1_length, yaml->link1_length, 1e-12);
  EXPECT_NEAR(mapped->link2_length, yaml->link2_length, 1e-12);
  EXPECT_EQ(mapped->joint_min, yaml->joint_min);
  EXPECT_EQ(mapped->joint_max, yaml->joint_max);
  for (int j = 0; j < 2; ++j) EXPECT_DOUBLE_EQ(chain.chain.joints[static_cast<size_t>(j)].velocity, joint_rate_max[j]);
}

TEST(Urdf, RotorAtEveryBodyVertex) {
  const urdf::Model model = loadUrdf();
  for (size_t i = 0; i < robot.body_vertices.size(); ++i) {
    const Eigen::Vector3d& v = robot.body_vertices[i];
    const auto joint = model.getJoint("rotor_" + std::to_string(i) + "_joint");
    ASSERT_TRUE(joint) << "no rotor for body vertex " << i;
    EXPECT_EQ(joint->parent_link_name, "base_link");
    const auto& p = joint->parent_to_joint_origin_transform.position;
    EXPECT_NEAR((Eigen::Vector3d(p.x, p.y, p.z) - v).norm(), 0.0, 1e-9) << "rotor " << i;
  }
  EXPECT_FALSE(model.getJoint("rotor_" + std::to_string(robot.body_vertices.size()) + "_joint"))
      << "more rotors than body vertices";
}

// Publishes the joint angles (fresh stamps) until robot_state_publisher's TF has them, then
// returns base_link -> frame at that stamp.
bool armTf(ros::Publisher& pub, const Eigen::Vector2d& theta, const std::string& frame,
           geometry_msgs::TransformStamped* out) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    sensor_msgs::JointState js;
    js.header.stamp = ros::Time::now();
    js.name = {"joint1", "joint2"};
    js.position = {theta(0), theta(1)};
    pub.publish(js);
    if (tf_buffer->canTransform("base_link", frame, js.header.stamp, ros::Duration(0.2))) {
      *out = tf_buffer->lookupTransform("base_link", frame, js.header.stamp);
      return true;
    }
  }
  return false;
}

TEST(Urdf, TfEqualsPlannerForwardKinematics) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>(joint_state_topic, 10);
  const Eigen::Vector2d lo = robot.jointMin(), hi = robot.jointMax();
  const std::vector<Eigen::Vector2d> angles = {
      {lo(0), lo(1)}, {hi(0), hi(1)}, {lo(0), hi(1)}, {hi(0), lo(1)},
      {M_PI / 2, 0.0}, {0.6, -0.9}, {1.2, 0.7}, {0.5 * (lo(0) + hi(0)), 0.3 * lo(1) + 0.7 * hi(1)}};
  for (const Eigen::Vector2d& theta : angles) {
    SCOPED_TRACE("theta = (" + std::to_string(theta(0)) + ", " + std::to_string(theta(1)) + ")");
    const am_planning::ChainPoints k = am_planning::armForwardKinematics(robot, theta);
    geometry_msgs::TransformStamped ee, elbow;
    ASSERT_TRUE(armTf(pub, theta, "end_effector", &ee)) << "no TF base_link -> end_effector from robot_state_publisher";
    ASSERT_TRUE(armTf(pub, theta, "elbow_link", &elbow));
    const Eigen::Isometry3d T = tf2::transformToEigen(ee);
    EXPECT_LT((T.translation() - k.endEffector()).norm(), kTol)
        << "TF " << T.translation().transpose() << " vs FK " << k.endEffector().transpose();
    EXPECT_LT((T.linear().col(0) - k.approach).norm(), kTol)
        << "end-effector x axis " << T.linear().col(0).transpose() << " vs approach " << k.approach.transpose();
    EXPECT_LT((tf2::transformToEigen(elbow).translation() - k.points[1]).norm(), kTol);  // joint 2: the elbow
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "urdf_rostest");
  ros::NodeHandle pnh("~");
  std::string robot_yaml;
  if (!pnh.getParam("robot_yaml", robot_yaml) || !pnh.getParam("planning/limits/joint_rate_max", joint_rate_max) ||
      !pnh.getParam("joint_state_topic", joint_state_topic)) {
    ROS_FATAL("urdf_rostest needs ~robot_yaml, ~planning (planning.yaml) and ~joint_state_topic");
    return 1;
  }
  robot = am_planning::io::loadRobotConfig(robot_yaml);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  tf_buffer = &buffer;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
