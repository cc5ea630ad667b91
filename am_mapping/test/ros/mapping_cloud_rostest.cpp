// rostest client: a PointCloud2 in a sensor frame is transformed with tf2 and inserted;
// the latched ~occupied_cells follows, and ~clear_map empties the map. Condition waits only.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <functional>
#include <mutex>

#include "wait_for.h"

using am_mapping_test::waitFor;

TEST(MappingCloud, CloudIsTransformedInsertedAndCleared) {
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<geometry_msgs::Point> cells;
  int messages = 0;
  auto sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/mapping/occupied_cells", 1, [&](const visualization_msgs::MarkerArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(m);
        ++messages;
        cells.clear();
        for (const auto& mk : a->markers) cells.insert(cells.end(), mk.points.begin(), mk.points.end());
      });
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m); return messages > 0; }, 30.0)) << "no latched map";
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_TRUE(cells.empty());
  }

  // A 0.4 m x 0.4 m patch 2 m ahead of the sensor (sensor x). The sensor is yawed by
  // +90 deg and 1 m up, so in the map the patch is at y = 2, z = 1.
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "sensor";
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(21 * 21);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j, ++x, ++y, ++z) {
      *x = 2.0f;
      *y = -0.2f + 0.02f * i;
      *z = -0.2f + 0.02f * j;
    }
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/mapping/cloud_in", 1);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 30.0));
  // Re-sent until it lands: the static transform may reach the nodelet after the first cloud.
  const bool inserted = waitFor(
      [&] {
        cloud.header.stamp = ros::Time::now();
        pub.publish(cloud);
        ros::WallDuration(0.1).sleep();
        std::lock_guard<std::mutex> l(m);
        return !cells.empty();
      },
      30.0);
  ASSERT_TRUE(inserted) << "the cloud never reached ~occupied_cells";
  {
    std::lock_guard<std::mutex> l(m);
    for (const auto& c : cells) {
      EXPECT_NEAR(c.y, 2.0, 0.1);
      EXPECT_NEAR(c.x, 0.0, 0.3);
      EXPECT_NEAR(c.z, 1.0, 0.3);
    }
    EXPECT_GE(cells.size(), 9u);
  }

  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::waitForService("/mapping/clear_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/mapping/clear_map", clear));
  EXPECT_TRUE(clear.response.success);
  EXPECT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m); return cells.empty(); }, 10.0));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mapping_cloud_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
