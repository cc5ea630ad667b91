// rostest client of test/sensor.test: the simulated camera and lidar against the true world.
//  1. Each publishes PointCloud2 in its own frame (sensor.yaml <model>/frame), stamped with the
//     simulated time of a pose, at about its rate.
//  2. TF base_link -> sensor frame (from the URDF) equals sensor.yaml's mount.
//  3. Every returned point, taken to the map frame through TF at the cloud's stamp, lies on the
//     surface of a scenario box (within 1 mm; yawed boxes included) or is a no-return point at
//     no_return_range; and the ray to it crosses no box (occlusion: nothing behind a surface).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>

#include "am_mapping/io/map_spec_yaml.h"
#include "am_planning/sim/depth_sensor.h"

namespace {

tf2_ros::Buffer* tf_buffer = nullptr;
am_mapping::MapSpec world_spec;

struct Model {
  std::string name, topic, frame;
  Eigen::Vector3d xyz, rpy;
  double rate_hz, max_range, no_return_range;
};

Model model(const std::string& name, const std::string& topic) {
  Model m;
  m.name = name;
  m.topic = topic;
  const std::string ns = "~sensor_config/" + name + "/";
  EXPECT_TRUE(ros::param::get(ns + "frame", m.frame));
  std::vector<double> xyz, rpy;
  EXPECT_TRUE(ros::param::get(ns + "mount/xyz", xyz) && xyz.size() == 3);
  EXPECT_TRUE(ros::param::get(ns + "mount/rpy", rpy) && rpy.size() == 3);
  m.xyz = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  m.rpy = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
  EXPECT_TRUE(ros::param::get(ns + "rate_hz", m.rate_hz));
  EXPECT_TRUE(ros::param::get(ns + "max_range", m.max_range));
  EXPECT_TRUE(ros::param::get(ns + "no_return_range", m.no_return_range));
  return m;
}

/// Waits (simulated time runs) until `count` clouds arrived on the topic; returns the last.
sensor_msgs::PointCloud2::ConstPtr waitClouds(const std::string& topic, int count, double* first_s, double* last_s) {
  ros::NodeHandle nh;
  sensor_msgs::PointCloud2::ConstPtr last;
  int got = 0;
  auto sub = nh.subscribe<sensor_msgs::PointCloud2>(topic, 10, [&](const sensor_msgs::PointCloud2::ConstPtr& msg) {
    if (got == 0) *first_s = msg->header.stamp.toSec();
    *last_s = msg->header.stamp.toSec();
    last = msg;
    ++got;
  });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (got < count && ros::WallTime::now() < deadline) ros::WallDuration(0.01).sleep();
  EXPECT_GE(got, count) << "clouds on " << topic;
  return last;
}

void checkSensor(const Model& m) {
  double first = 0.0, last_stamp = 0.0;
  const auto cloud = waitClouds(m.topic, 12, &first, &last_stamp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->header.frame_id, m.frame);
  // 11 periods between the first and the 12th frame (stamps are odometry stamps, 50 Hz).
  EXPECT_NEAR((last_stamp - first) / 11.0, 1.0 / m.rate_hz, 0.25 / m.rate_hz);

  // The mount through TF (the URDF's fixed joint) equals sensor.yaml's.
  const Eigen::Isometry3d T_B_S = tf2::transformToEigen(tf_buffer->lookupTransform("base_link", m.frame, ros::Time(0),
                                                                                   ros::Duration(10.0)));
  EXPECT_LT((T_B_S.translation() - m.xyz).norm(), 1e-6);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(m.rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(m.rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(m.rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
  EXPECT_LT((T_B_S.linear() - R).norm(), 1e-6);

  const Eigen::Isometry3d T_W_S = tf2::transformToEigen(tf_buffer->lookupTransform("map", m.frame, cloud->header.stamp,
                                                                                   ros::Duration(10.0)));
  const am_planning::SimulatedWorld world(world_spec.boxes, nullptr);
  const Eigen::Vector3d origin = T_W_S.translation();
  int hits = 0, no_returns = 0;
  for (sensor_msgs::PointCloud2ConstIterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z"); x != x.end();
       ++x, ++y, ++z) {
    const Eigen::Vector3d p_S(*x, *y, *z);
    const double range = p_S.norm();
    const Eigen::Vector3d p = T_W_S * p_S;
    if (std::abs(range - m.no_return_range) < 1e-4) {
      ++no_returns;
      // Nothing lies along a no-return ray within max_range.
      EXPECT_TRUE(std::isinf(world.castRay(origin, (p - origin).normalized(), m.max_range))) << p.transpose();
      continue;
    }
    ++hits;
    double surface = std::numeric_limits<double>::infinity();
    for (const auto& b : world_spec.boxes) surface = std::min(surface, b.distance(p));
    bool deep_inside = false;
    for (const auto& b : world_spec.boxes) deep_inside = deep_inside || b.contains(p, -1e-3);
    EXPECT_LT(surface, 1e-3) << m.name << " point " << p.transpose() << " on no box surface";
    EXPECT_FALSE(deep_inside) << m.name << " point " << p.transpose() << " inside a box";
    // Occlusion: the ray to the point crosses no box before it.
    EXPECT_TRUE(std::isinf(world.castRay(origin, (p - origin).normalized(), range - 2e-3))) << p.transpose();
  }
  EXPECT_GT(hits, 50) << m.name << " sees the scenario's boxes";
  EXPECT_GT(no_returns, 0) << m.name;
}

TEST(Sensor, CameraCloudsLieOnTheTrueBoxes) { checkSensor(model("camera", "/sensor/cloud")); }

TEST(Sensor, LidarCloudsLieOnTheTrueBoxes) { checkSensor(model("lidar", "/sensor_lidar/cloud")); }

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sensor_rostest");
  ros::NodeHandle pnh("~");
  std::string scenario;
  if (!pnh.getParam("scenario_file", scenario)) {
    ROS_FATAL("~scenario_file is required");
    return 1;
  }
  world_spec = am_mapping::io::loadMapSpecFromScenario(scenario);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  tf_buffer = &buffer;
  return RUN_ALL_TESTS();
}
