// The conversions the mapping and planning nodelets share: round trips and marker layout.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <functional>
#include <limits>

#include "am_mapping/ros/conversions.h"
#include "am_mapping/ros/map_snapshot.h"
#include "am_mapping/ros/reason_throttle.h"

using namespace am_mapping;

TEST(Conversions, PolyhedronRoundTrip) {
  Polyhedron p = Polyhedron::fromBox(Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(1, 2, 3));
  p.addHalfSpace(Eigen::Vector3d(1, 1, 1), 2.0);
  const am_msgs::Polyhedron msg = ros_util::polyhedronToMsg(p);
  ASSERT_EQ(msg.normals.size(), 7u);
  ASSERT_EQ(msg.points.size(), 7u);
  const Polyhedron back = ros_util::polyhedronFromMsg(msg);
  EXPECT_TRUE(back.A.isApprox(p.A, 1e-12));
  EXPECT_TRUE(back.b.isApprox(p.b, 1e-12));
  EXPECT_TRUE(back.seed.isApprox(p.seed, 1e-12));
}

TEST(Conversions, CorridorMessageAndMarkers) {
  Corridor c = {Polyhedron::fromBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)),
                Polyhedron::fromBox(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(2, 1, 1))};
  const std::vector<Eigen::Vector3d> path = {{0.2, 0.5, 0.5}, {0.75, 0.5, 0.5}, {1.8, 0.5, 0.5}};
  const ros::Time stamp(12.5);
  const am_msgs::Corridor msg = ros_util::corridorToMsg(c, path, "map", stamp);
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.header.stamp, stamp);
  ASSERT_EQ(msg.polyhedra.size(), 2u);
  ASSERT_EQ(msg.path.size(), 3u);
  EXPECT_EQ(ros_util::corridorFromMsg(msg).size(), 2u);
  EXPECT_TRUE(ros_util::pathFromMsg(msg)[1].isApprox(path[1]));

  const auto markers = ros_util::corridorToMarkers(c, "map", stamp);
  ASSERT_EQ(markers.markers.size(), 5u);
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  for (int i = 0; i < 2; ++i) {
    const auto& faces = markers.markers[size_t(1 + 2 * i)];
    const auto& edges = markers.markers[size_t(2 + 2 * i)];
    EXPECT_EQ(faces.type, visualization_msgs::Marker::TRIANGLE_LIST);
    EXPECT_EQ(faces.points.size(), 6u * 2u * 3u);  // a box: 6 quads, 2 triangles each
    EXPECT_EQ(edges.type, visualization_msgs::Marker::LINE_LIST);
    EXPECT_EQ(edges.points.size(), 6u * 4u * 2u);
    for (const auto& p : faces.points) EXPECT_LE(c[size_t(i)].maxViolation({p.x, p.y, p.z}), 1e-9);
  }
  const nav_msgs::Path pm = ros_util::pathToMsg(path, "map", stamp);
  ASSERT_EQ(pm.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(pm.poses[2].pose.position.x, 1.8);
}

TEST(Conversions, OccupiedCellsFollowOctomapServer) {
  MapSpec spec;
  spec.boxes.push_back({{0.0, 0.0, 0.0}, {0.3, 0.2, 0.1}, 0.0});
  const auto map = OccupancyMap::fromSpec(spec);
  const auto arr = ros_util::occupiedCellsToMarkers(*map, "map", ros::Time(1.0));
  ASSERT_EQ(arr.markers.size(), 17u);  // one CUBE_LIST per tree depth 0..16
  size_t points = 0;
  for (size_t d = 0; d < arr.markers.size(); ++d) {
    const auto& m = arr.markers[d];
    EXPECT_EQ(m.type, visualization_msgs::Marker::CUBE_LIST);
    EXPECT_EQ(m.id, int(d));
    EXPECT_EQ(m.ns, "map");
    EXPECT_EQ(m.action, m.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD);
    EXPECT_EQ(m.colors.size(), m.points.size());
    points += m.points.size();
  }
  EXPECT_EQ(points, 6u);  // 3 x 2 x 1 voxels at full depth, none merged
  EXPECT_NEAR(arr.markers[16].scale.x, 0.1, 1e-9);
}

namespace {

/// n points (i, 2i, 3i) in "xyz" float32 layout (point_step 16: padded), point i NaN when nan(i).
sensor_msgs::PointCloud2 cloudOf(int n, const std::function<bool(int)>& nan) {
  sensor_msgs::PointCloud2 cloud;
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(n);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (int i = 0; i < n; ++i, ++x, ++y, ++z) {
    *x = nan(i) ? std::numeric_limits<float>::quiet_NaN() : float(i);
    *y = 2.0f * i;
    *z = i == 5 ? std::numeric_limits<float>::infinity() : 3.0f * i;
  }
  return cloud;
}

}  // namespace

TEST(Conversions, CloudPointsAreReadOnlyFromAValidLayout) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 0, 0);
  std::vector<Eigen::Vector3d> pts;
  std::size_t skipped = 0;
  std::string why;
  const sensor_msgs::PointCloud2 good = cloudOf(10, [](int i) { return i == 2 || i == 7; });
  ASSERT_TRUE(ros_util::cloudPoints(good, T, 100, &pts, &skipped, &why)) << why;
  EXPECT_EQ(skipped, 3u);  // two NaN x, one inf z
  ASSERT_EQ(pts.size(), 7u);
  EXPECT_TRUE(pts[2].isApprox(Eigen::Vector3d(4, 6, 9)));  // point 3, moved by T

  auto refused = [&](sensor_msgs::PointCloud2 c, std::size_t max_points, const std::string& part) {
    pts.assign(3, Eigen::Vector3d::Zero());
    const bool ok = ros_util::cloudPoints(c, T, max_points, &pts, &skipped, &why);
    EXPECT_FALSE(ok) << part;
    EXPECT_NE(why.find(part), std::string::npos) << why;
    EXPECT_TRUE(pts.empty());
  };
  refused(good, 9, "more than max_cloud_points 9");
  sensor_msgs::PointCloud2 c = good;
  c.point_step = 8;  // z at offset 8 no longer fits
  refused(c, 100, "does not fit in point_step");
  c = good;
  c.data.resize(c.data.size() - 1);
  refused(c, 100, "does not hold");
  c = good;
  c.width = 1000001;  // claims 10^6 + 1 points in 160 bytes
  refused(c, 2000000, "does not hold");
  c = good;
  c.row_step = 4;
  refused(c, 100, "does not hold");
  c = good;
  c.fields.pop_back();
  refused(c, 100, "no float32 field z");
  c = good;
  c.fields[1].datatype = sensor_msgs::PointField::FLOAT64;
  refused(c, 100, "no float32 field y");
}

TEST(Conversions, ReasonKeysIgnoreNumbersOnly) {
  using am_mapping::ros_util::reasonKey;
  EXPECT_EQ(reasonKey("stamped 3.250 s in the past (max_cloud_age 1.000 s)"),
            reasonKey("stamped 12.5 s in the past (max_cloud_age 1.000 s)"));
  EXPECT_EQ(reasonKey("all 3 points invalid"), "all # points invalid");
  EXPECT_NE(reasonKey("field z at offset 8 does not fit in point_step 8"), reasonKey("data of 12 bytes does not hold 1 rows"));
  EXPECT_NE(reasonKey("no transform a -> map"), reasonKey("no transform b -> map"));
  am_mapping::ros_util::PerReasonThrottle t(60.0);
  EXPECT_TRUE(t.pass("a"));
  EXPECT_TRUE(t.pass("b"));
  EXPECT_FALSE(t.pass("a"));  // interleaved: still throttled per reason
  EXPECT_FALSE(t.pass("b"));
}

TEST(Conversions, FrontierMarkersAreOneCubeList) {
  std_msgs::ColorRGBA c;
  c.r = 1.0f;
  c.a = 0.5f;
  auto a = ros_util::frontierToMarkers({{0.05, 0.05, 0.05}, {0.15, 0.05, 0.05}}, 0.1, c, "map", ros::Time(1));
  ASSERT_EQ(a.markers.size(), 1u);
  EXPECT_EQ(a.markers[0].type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(a.markers[0].ns, "frontier");
  EXPECT_EQ(a.markers[0].points.size(), 2u);
  EXPECT_FLOAT_EQ(a.markers[0].color.a, 0.5f);
  a = ros_util::frontierToMarkers({}, 0.1, c, "map", ros::Time(1));
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETE);
}

TEST(Conversions, BoxesAreOneCubeEachAfterADeleteAll) {
  BoxObstacle a, b;
  a.min = Eigen::Vector3d(0.0, -1.0, -0.5);
  a.max = Eigen::Vector3d(0.6, 1.0, 1.2);
  b.min = Eigen::Vector3d(1.0, 1.0, 0.0);
  b.max = Eigen::Vector3d(2.0, 1.5, 0.4);
  b.yaw = 0.3;
  const auto arr = ros_util::boxesToMarkers({a, b}, "map", ros::Time(5.0));
  ASSERT_EQ(arr.markers.size(), 3u);
  EXPECT_EQ(arr.markers[0].action, visualization_msgs::Marker::DELETEALL);
  for (int k = 1; k < 3; ++k) {
    const auto& m = arr.markers[k];
    const BoxObstacle& box = k == 1 ? a : b;
    EXPECT_EQ(m.type, visualization_msgs::Marker::CUBE);
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_NEAR(m.pose.position.x, 0.5 * (box.min.x() + box.max.x()), 1e-12);
    EXPECT_NEAR(m.pose.position.z, 0.5 * (box.min.z() + box.max.z()), 1e-12);
    EXPECT_NEAR(m.scale.y, box.max.y() - box.min.y(), 1e-12);
    EXPECT_NEAR(2.0 * std::atan2(m.pose.orientation.z, m.pose.orientation.w), box.yaw, 1e-12);
  }
  EXPECT_EQ(ros_util::boxesToMarkers({}, "map", ros::Time(5.0)).markers.size(), 1u);  // clears old boxes
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "conversions_test");
  return RUN_ALL_TESTS();
}
