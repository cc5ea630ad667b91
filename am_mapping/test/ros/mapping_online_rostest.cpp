// rostest client of mapping_online.test: the mapping nodelet building a map from clouds.
// Tests run in order against one nodelet; each waits on conditions with timeouts.
#include <am_msgs/MapSnapshot.h>
#include <am_msgs/SensorStatus.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <visualization_msgs/MarkerArray.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "am_mapping/ros/map_snapshot.h"
#include "wait_for.h"

using am_mapping::OccupancyMap;
using am_mapping_test::waitFor;
using Status = am_msgs::SensorStatus;

namespace {

const Eigen::Vector3d kSensor(-1.0, 0.0, 1.0);  // test_sensor in map (mapping_online.test), axes as map

/// Everything the nodelets publish, recorded.
struct Observer {
  std::mutex m;
  std::vector<Status> statuses;
  std::vector<am_msgs::MapSnapshot::ConstPtr> snapshots;
  visualization_msgs::MarkerArray::ConstPtr frontier;
  std::vector<std::string> warnings;
  std::vector<ros::Subscriber> subs;

  void start(ros::NodeHandle& nh) {
    subs.push_back(nh.subscribe<Status>("/mapping/sensor_status", 50, [this](const Status::ConstPtr& s) {
      std::lock_guard<std::mutex> l(m);
      statuses.push_back(*s);
    }));
    subs.push_back(nh.subscribe<am_msgs::MapSnapshot>("/mapping/map_snapshot", 50,
                                                      [this](const am_msgs::MapSnapshot::ConstPtr& s) {
                                                        std::lock_guard<std::mutex> l(m);
                                                        snapshots.push_back(s);
                                                      }));
    subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>(
        "/mapping/frontier", 5, [this](const visualization_msgs::MarkerArray::ConstPtr& a) {
          std::lock_guard<std::mutex> l(m);
          frontier = a;
        }));
    subs.push_back(nh.subscribe<rosgraph_msgs::Log>("/rosout", 500, [this](const rosgraph_msgs::Log::ConstPtr& log) {
      std::lock_guard<std::mutex> l(m);
      if (log->level >= rosgraph_msgs::Log::WARN) warnings.push_back(log->name + ": " + log->msg);
    }));
  }
  Status lastStatus() {
    std::lock_guard<std::mutex> l(m);
    return statuses.empty() ? Status() : statuses.back();
  }
  std::size_t numStatuses() {
    std::lock_guard<std::mutex> l(m);
    return statuses.size();
  }
  am_msgs::MapSnapshot::ConstPtr lastSnapshot() {
    std::lock_guard<std::mutex> l(m);
    return snapshots.empty() ? nullptr : snapshots.back();
  }
  bool warned(const std::string& part) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& w : warnings)
      if (w.find(part) != std::string::npos) return true;
    return false;
  }
  /// Waits for a status taken after now with `pred` true.
  bool statusSoon(const std::function<bool(const Status&)>& pred, double timeout) {
    const ros::Time after = ros::Time::now();
    return waitFor([&] {
      const Status s = lastStatus();
      return s.header.stamp > after && pred(s);
    }, timeout);
  }
};

Observer* g_obs = nullptr;
ros::Publisher g_cloud_pub, g_odom_pub;

/// An unorganised x/y/z float32 cloud of map points, in test_sensor.
sensor_msgs::PointCloud2 cloudOf(const std::vector<Eigen::Vector3d>& map_points, ros::Time stamp = ros::Time::now(),
                                 const std::string& frame = "test_sensor") {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(map_points.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (const auto& p : map_points) {
    const Eigen::Vector3d s = p - kSensor;
    *x = float(s.x());
    *y = float(s.y());
    *z = float(s.z());
    ++x, ++y, ++z;
  }
  return c;
}

std::unique_ptr<OccupancyMap> mapAfter(uint64_t revision, double timeout = 10.0) {
  am_msgs::MapSnapshot::ConstPtr s;
  if (!waitFor([&] { s = g_obs->lastSnapshot(); return s && s->revision != revision; }, timeout)) return nullptr;
  return am_mapping::ros_util::mapFromSnapshot(*s);
}

enum Cell { kUnknown, kFree, kOccupied };
Cell cellState(const OccupancyMap& m, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* n = m.tree().search(p.x(), p.y(), p.z());
  return n == nullptr ? kUnknown : m.tree().isNodeOccupied(n) ? kOccupied : kFree;
}

uint64_t currentRevision() {
  const auto s = g_obs->lastSnapshot();
  return s ? s->revision : 0;
}

}  // namespace

TEST(MappingOnline, WaitingBeforeTheFirstCloud) {
  ASSERT_TRUE(waitFor([] { return g_obs->numStatuses() > 0 && g_obs->lastSnapshot(); }, 30.0)) << "no status / snapshot";
  const Status s = g_obs->lastStatus();
  EXPECT_EQ(s.status, Status::WAITING) << s.reason;
  EXPECT_EQ(s.clouds_inserted, 0u);
  EXPECT_DOUBLE_EQ(s.last_cloud_age, -1.0);
  const auto snap = g_obs->lastSnapshot();
  EXPECT_EQ(snap->revision, s.map_revision);
  EXPECT_NEAR(snap->resolution, 0.1, 1e-12);
  EXPECT_NEAR(snap->bounds_min.x, -3.0, 1e-12);
  EXPECT_NEAR(snap->bounds_max.z, 3.0, 1e-12);
  EXPECT_EQ(am_mapping::ros_util::mapFromSnapshot(*snap)->tree().size(), 0u);  // everything unobserved
}

TEST(MappingOnline, FreeBubbleOnceAtTheFirstValidOdometry) {
  const uint64_t rev = currentRevision();
  nav_msgs::Odometry odom;
  odom.header.frame_id = "map";
  odom.pose.pose.orientation.w = 1.0;
  odom.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(waitFor([] { return g_odom_pub.getNumSubscribers() > 0; }, 20.0));
  g_odom_pub.publish(odom);
  EXPECT_TRUE(waitFor([] { return g_obs->warned("odometry with a non-finite pose"); }, 10.0));
  const Eigen::Vector3d c(1.5, 1.5, 1.5);
  odom.pose.pose.position.x = c.x();
  odom.pose.pose.position.y = c.y();
  odom.pose.pose.position.z = c.z();
  odom.header.stamp = ros::Time::now();
  g_odom_pub.publish(odom);
  const auto map = mapAfter(rev);
  ASSERT_TRUE(map) << "no snapshot after the bubble";
  for (double d : {0.0, 0.2, 0.4}) EXPECT_EQ(cellState(*map, c + Eigen::Vector3d(d, 0, 0)), kFree) << d;
  EXPECT_EQ(cellState(*map, c + Eigen::Vector3d(0.7, 0, 0)), kUnknown);
  EXPECT_EQ(cellState(*map, c - Eigen::Vector3d(0, 0, 0.7)), kUnknown);
  // The frontier is the bubble's skin.
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(g_obs->m);
    return g_obs->frontier && !g_obs->frontier->markers.empty() && !g_obs->frontier->markers[0].points.empty();
  }, 10.0));
  {
    std::lock_guard<std::mutex> l(g_obs->m);
    const auto& mk = g_obs->frontier->markers[0];
    EXPECT_EQ(mk.type, visualization_msgs::Marker::CUBE_LIST);
    EXPECT_NEAR(mk.scale.x, 0.05, 1e-9);  // half a voxel
    for (const auto& p : mk.points) {
      const double r = (Eigen::Vector3d(p.x, p.y, p.z) - c).norm();
      EXPECT_GT(r, 0.3);
      EXPECT_LT(r, 0.51);
    }
  }
  // A second odometry elsewhere adds no second bubble (checked on the next cloud's map below).
  odom.pose.pose.position.x = -1.5;
  g_odom_pub.publish(odom);
}

TEST(MappingOnline, SelfFilterKeepsOnlyFreeSpacePoints) {
  const uint64_t rev = currentRevision();
  // On the robot: body (0, 0, 1) +- (0.25, 0.25, 0.1), arm x = y = 0 from z = 0.9 down to 0.5,
  // the tool around (0, 0, 0.5). In free space: three points well away from it.
  const std::vector<Eigen::Vector3d> on = {{0, 0, 1}, {0.22, -0.2, 1.08}, {0.0, 0.07, 0.7}, {0.05, 0, 0.8},
                                           {0.0, 0.0, 0.44}, {0.04, 0.03, 0.5}};
  const std::vector<Eigen::Vector3d> free = {{0.05, 1.05, 1.05}, {0.05, -1.05, 0.55}, {1.05, 0.05, 1.85}};
  std::vector<Eigen::Vector3d> pts = on;
  pts.insert(pts.end(), free.begin(), free.end());
  ASSERT_TRUE(waitFor([] { return g_cloud_pub.getNumSubscribers() > 0; }, 20.0));
  const uint32_t inserted = g_obs->lastStatus().clouds_inserted;
  g_cloud_pub.publish(cloudOf(pts));
  ASSERT_TRUE(g_obs->statusSoon([&](const Status& s) { return s.clouds_inserted > inserted; }, 10.0));
  EXPECT_EQ(g_obs->lastStatus().status, Status::OK) << g_obs->lastStatus().reason;
  const auto map = mapAfter(rev);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->numOccupied(), free.size());
  for (const auto& p : free) EXPECT_EQ(cellState(*map, p), kOccupied) << p.transpose();
  for (const auto& p : on) EXPECT_NE(cellState(*map, p), kOccupied) << p.transpose();
  EXPECT_EQ(cellState(*map, {-1.5, 1.5, 1.5}), kUnknown) << "a second free bubble";
}

namespace {

/// Publishes `cloud`, expects a warning with `part`, one more dropped cloud and no map change.
void expectRefused(const sensor_msgs::PointCloud2& cloud, const std::string& part, const std::string& what) {
  const Status before = g_obs->lastStatus();
  const ros::WallTime t0 = ros::WallTime::now();
  g_cloud_pub.publish(cloud);
  EXPECT_TRUE(waitFor([&] { return g_obs->warned(part); }, 10.0)) << what << ": no warning '" << part << "'";
  const double ms = (ros::WallTime::now() - t0).toSec() * 1e3;
  EXPECT_TRUE(g_obs->statusSoon([&](const Status& s) { return s.clouds_dropped > before.clouds_dropped; }, 5.0)) << what;
  const Status after = g_obs->lastStatus();
  EXPECT_EQ(after.clouds_inserted, before.clouds_inserted) << what;
  EXPECT_EQ(after.map_revision, before.map_revision) << what << ": the map changed";
  std::printf("refused: %-28s in %7.1f ms: '%s'\n", what.c_str(), ms, part.c_str());
}

}  // namespace

TEST(MappingOnline, BadCloudsAreRefusedWithTheirReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectRefused(cloudOf(std::vector<Eigen::Vector3d>(10, Eigen::Vector3d(nan, 0, 1))), "all 10 points invalid",
                "all points NaN");
  expectRefused(cloudOf({{1, 1, 1}}, ros::Time::now(), "nowhere"), "no transform nowhere -> map", "unknown frame");
  expectRefused(cloudOf({{1, 1, 1}}, ros::Time::now() - ros::Duration(3.0)), "in the past", "stamped 3 s ago");
  expectRefused(cloudOf({{1, 1, 1}}, ros::Time::now() + ros::Duration(1.0)), "in the future", "stamped 1 s ahead");
  sensor_msgs::PointCloud2 big = cloudOf({{1, 1, 1}});
  big.width = 1000001;  // one more than max_cloud_points
  big.row_step = big.width * big.point_step;
  big.data.assign(size_t(big.row_step), 0);
  expectRefused(big, "1000001 points (1000001 x 1), more than max_cloud_points 1000000", "10^6 + 1 points");
  // The second nodelet's body frame is on no TF: every cloud it gets is dropped.
  EXPECT_TRUE(waitFor([] { return g_obs->warned("no transform of the self-filter frame test_nobody_publishes_this"); }, 10.0));
}

TEST(MappingOnline, OrganisedDepthFrameIsTakenAndDownsampled) {
  // 640 x 480, every third pixel NaN: a wall 3 m ahead of the sensor (map x = 2), 2.4 m x 1.8 m.
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "test_sensor";
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(640 * 480);
  c.width = 640;
  c.height = 480;
  c.row_step = c.width * c.point_step;
  c.is_dense = false;
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (int r = 0; r < 480; ++r)
    for (int k = 0; k < 640; ++k, ++x, ++y, ++z) {
      const bool hole = (r * 640 + k) % 3 == 0;
      *x = hole ? std::numeric_limits<float>::quiet_NaN() : 3.0f;
      *y = -1.2f + 2.4f * float(k) / 639.0f;
      *z = -0.9f + 1.8f * float(r) / 479.0f;
    }
  const uint64_t rev = currentRevision();
  const uint32_t inserted = g_obs->lastStatus().clouds_inserted;
  const ros::WallTime t0 = ros::WallTime::now();
  c.header.stamp = ros::Time::now();
  g_cloud_pub.publish(c);
  const auto map = mapAfter(rev, 20.0);
  const double ms = (ros::WallTime::now() - t0).toSec() * 1e3;
  ASSERT_TRUE(map) << "the 640 x 480 frame was not inserted";
  EXPECT_TRUE(g_obs->statusSoon([&](const Status& s) { return s.clouds_inserted > inserted; }, 5.0));
  EXPECT_TRUE(waitFor([] { return g_obs->warned("102400 non-finite points: those were skipped"); }, 5.0));
  // Downsampled to the map resolution: one voxel per 0.1 m cell of the wall, not 204,800 points.
  const std::size_t wall = map->numOccupied() - 3;  // the three free-space points of the self-filter test
  EXPECT_GE(wall, 24u * 18u);
  EXPECT_LE(wall, 26u * 20u);
  for (double yy : {-1.0, 0.0, 1.0}) EXPECT_EQ(cellState(*map, {2.0, yy, 1.0}), kOccupied) << yy;
  std::printf("640 x 480 organised frame: published -> snapshot of the new map in %.1f ms, %zu wall voxels\n", ms, wall);
}

TEST(MappingOnline, SilenceTimesOutAndRefusalsAreDropping) {
  EXPECT_TRUE(g_obs->statusSoon([](const Status& s) { return s.status == Status::TIMEOUT; }, 5.0))
      << g_obs->lastStatus().reason;
  EXPECT_NE(g_obs->lastStatus().reason.find("no cloud inserted for"), std::string::npos) << g_obs->lastStatus().reason;
  EXPECT_GT(g_obs->lastStatus().last_cloud_age, 1.0);
  // Clouds that keep arriving stale: DROPPING, with their reason.
  const bool dropping = waitFor([] {
    g_cloud_pub.publish(cloudOf({{1, 1, 1}}, ros::Time::now() - ros::Duration(5.0)));
    ros::WallDuration(0.1).sleep();
    const Status s = g_obs->lastStatus();
    return s.status == Status::DROPPING;
  }, 10.0);
  EXPECT_TRUE(dropping) << g_obs->lastStatus().reason;
  EXPECT_NE(g_obs->lastStatus().reason.find("in the past"), std::string::npos) << g_obs->lastStatus().reason;
  // And a good cloud makes it OK again.
  g_cloud_pub.publish(cloudOf({{0.05, 2.05, 0.05}}));
  EXPECT_TRUE(g_obs->statusSoon([](const Status& s) { return s.status == Status::OK; }, 5.0)) << g_obs->lastStatus().reason;
}

TEST(MappingOnline, EverySnapshotIsOneRevisionAndMatchesTheStatus) {
  std::vector<am_msgs::MapSnapshot::ConstPtr> snaps;
  {
    std::lock_guard<std::mutex> l(g_obs->m);
    snaps = g_obs->snapshots;
  }
  // The initial map, the bubble, the self-filter cloud, the depth frame, the last good cloud.
  ASSERT_GE(snaps.size(), 5u);
  for (std::size_t i = 1; i < snaps.size(); ++i) EXPECT_NE(snaps[i]->revision, snaps[i - 1]->revision);
  const uint64_t last = snaps.back()->revision;
  EXPECT_TRUE(g_obs->statusSoon([&](const Status& s) { return s.map_revision == last; }, 5.0));
  const auto map = am_mapping::ros_util::mapFromSnapshot(*snaps.back());
  EXPECT_EQ(cellState(*map, {0.05, 2.05, 0.05}), kOccupied);
  am_msgs::MapSnapshot bad = *snaps.back();
  bad.resolution = 0.2;
  EXPECT_THROW(am_mapping::ros_util::mapFromSnapshot(bad), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mapping_online_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  Observer obs;
  obs.start(nh);
  g_obs = &obs;
  g_cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/mapping/cloud_in", 5);
  g_odom_pub = nh.advertise<nav_msgs::Odometry>("/test/odom", 5);
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
