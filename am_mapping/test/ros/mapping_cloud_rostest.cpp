// rostest client: a PointCloud2 in a sensor frame is transformed with tf2 and inserted;
// the latched ~occupied_cells follows, and ~clear_map empties the map; ~add_boxes adds exact
// boxes or refuses a bad request with the reason. Condition waits only.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <am_msgs/AddBoxes.h>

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

TEST(MappingCloud, BoxesAreAddedOrRefusedWithAReason) {
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<geometry_msgs::Point> cells;
  auto sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/mapping/occupied_cells", 1, [&](const visualization_msgs::MarkerArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(m);
        cells.clear();
        for (const auto& mk : a->markers) cells.insert(cells.end(), mk.points.begin(), mk.points.end());
      });
  ASSERT_TRUE(ros::service::waitForService("/mapping/add_boxes", ros::Duration(10.0)));
  am_msgs::AddBoxes bad;
  geometry_msgs::Point lo, hi;
  lo.x = 1.0, lo.y = -0.3, lo.z = 0.2;
  hi.x = 0.8, hi.y = 0.3, hi.z = 0.6;  // max.x < min.x
  bad.request.min = {lo};
  bad.request.max = {hi};
  ASSERT_TRUE(ros::service::call("/mapping/add_boxes", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.reason.find("box 0: min must be < max"), std::string::npos) << bad.response.reason;
  am_msgs::AddBoxes sizes;
  sizes.request.min = {lo};
  ASSERT_TRUE(ros::service::call("/mapping/add_boxes", sizes));
  EXPECT_FALSE(sizes.response.success);
  // A 0.2 m box yawed by 0.3 rad at x 1.0 .. 1.2: its voxels appear there.
  hi.x = 1.2;
  am_msgs::AddBoxes good;
  good.request.min = {lo};
  good.request.max = {hi};
  good.request.yaw = {0.3};
  ASSERT_TRUE(ros::service::call("/mapping/add_boxes", good));
  EXPECT_TRUE(good.response.success) << good.response.reason;
  EXPECT_EQ(good.response.boxes, 1u);
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(m); return !cells.empty(); }, 10.0));
  std::lock_guard<std::mutex> l(m);
  for (const auto& c : cells) {
    EXPECT_NEAR(c.x, 1.1, 0.3);
    EXPECT_NEAR(c.y, 0.0, 0.45);
    EXPECT_NEAR(c.z, 0.4, 0.3);
  }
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
