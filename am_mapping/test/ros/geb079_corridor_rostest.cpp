// rostest client: the mapping nodelet with geb079.bt answers ~compute_corridor with a
// valid corridor and publishes its latched outputs. Waits are condition-based.
#include <am_msgs/ComputeCorridor.h>
#include <am_msgs/Corridor.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <functional>
#include <mutex>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_mapping/polyhedron.h"
#include "wait_for.h"

namespace {

using am_mapping_test::waitFor;

am_mapping::Polyhedron fromMsg(const am_msgs::Polyhedron& m) {
  am_mapping::Polyhedron p;
  for (size_t i = 0; i < m.normals.size(); ++i) {
    const Eigen::Vector3d n(m.normals[i].x, m.normals[i].y, m.normals[i].z);
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    p.addHalfSpace(n, n.dot(Eigen::Vector3d(m.points[i].x, m.points[i].y, m.points[i].z)));
  }
  return p;
}

geometry_msgs::Point pt(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

Eigen::Vector3d toEigen(const geometry_msgs::Point& p) { return Eigen::Vector3d(p.x, p.y, p.z); }

// The nodelet's latched outputs, as last received: the corridor, its path and the number of
// points in the occupied_cells markers.
class LatchedOutputs {
 public:
  explicit LatchedOutputs(ros::NodeHandle& nh) {
    corridor_sub_ =
        nh.subscribe<am_msgs::Corridor>("/mapping/corridor", 1, [this](const am_msgs::Corridor::ConstPtr& c) {
          std::lock_guard<std::mutex> l(m_);
          corridor_ = c;
        });
    path_sub_ = nh.subscribe<nav_msgs::Path>("/mapping/path", 1, [this](const nav_msgs::Path::ConstPtr& p) {
      std::lock_guard<std::mutex> l(m_);
      path_ = p;
    });
    cells_sub_ = nh.subscribe<visualization_msgs::MarkerArray>(
        "/mapping/occupied_cells", 1, [this](const visualization_msgs::MarkerArray::ConstPtr& a) {
          std::lock_guard<std::mutex> l(m_);
          cell_points_ = 0;
          for (const auto& mk : a->markers) cell_points_ += mk.points.size();
        });
  }
  LatchedOutputs(const LatchedOutputs&) = delete;  // the callbacks hold `this`
  LatchedOutputs& operator=(const LatchedOutputs&) = delete;

  bool waitForCellPoints(size_t more_than, double timeout_s) {
    return waitFor([&] { std::lock_guard<std::mutex> l(m_); return cell_points_ > more_than; }, timeout_s);
  }
  bool waitForCorridor(size_t polyhedra, double timeout_s) {
    return waitFor(
        [&] { std::lock_guard<std::mutex> l(m_); return corridor_ && corridor_->polyhedra.size() == polyhedra; },
        timeout_s);
  }
  bool waitForPath(size_t poses, double timeout_s) {
    return waitFor([&] { std::lock_guard<std::mutex> l(m_); return path_ && path_->poses.size() == poses; }, timeout_s);
  }

 private:
  std::mutex m_;
  am_msgs::Corridor::ConstPtr corridor_;
  nav_msgs::Path::ConstPtr path_;
  size_t cell_points_ = 0;
  ros::Subscriber corridor_sub_, path_sub_, cells_sub_;
};

// No occupied voxel of the map inside any polyhedron: near ones have their centre and 8 points
// near their corners outside.
void expectNoVoxelInside(const am_mapping::OccupancyMap& map, const std::vector<am_mapping::Polyhedron>& polys) {
  const double h = 0.5 * map.resolution();
  for (size_t i = 0; i < polys.size(); ++i)
    for (const auto& v : map.occupiedVoxelCentres()) {
      if (polys[i].maxViolation(v) > 2.0 * h) continue;
      for (int k = 0; k < 9; ++k) {
        Eigen::Vector3d q = v;
        if (k < 8)
          for (int a = 0; a < 3; ++a) q(a) += ((k >> a) & 1 ? 0.98 : -0.98) * h;
        ASSERT_GE(polys[i].maxViolation(q), -1e-9) << "polyhedron " << i << " contains voxel " << v.transpose();
      }
    }
}

// Every path segment, sampled at 101 points, inside the corridor.
void expectPathInside(const std::vector<geometry_msgs::Point>& path, const std::vector<am_mapping::Polyhedron>& polys) {
  for (size_t s = 0; s + 1 < path.size(); ++s)
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector3d a = toEigen(path[s]), b = toEigen(path[s + 1]);
      const Eigen::Vector3d q = a + (b - a) * (k / 100.0);
      bool in = false;
      for (const auto& p : polys) in = in || p.contains(q);
      ASSERT_TRUE(in) << q.transpose();
    }
}

// Consecutive polyhedra share a path point inside both: an overlap with an interior.
void expectNeighboursShareAPathPoint(const std::vector<geometry_msgs::Point>& path,
                                     const std::vector<am_mapping::Polyhedron>& polys) {
  for (size_t i = 1; i < polys.size(); ++i) {
    bool shared = false;
    for (const auto& p : path)
      shared = shared || (polys[i - 1].contains(toEigen(p), 1e-4) && polys[i].contains(toEigen(p), 1e-4));
    EXPECT_TRUE(shared) << "polyhedra " << i - 1 << " and " << i;
  }
}

}  // namespace

TEST(Geb079Corridor, HallwayCorridorIsValidAndPublished) {
  ros::NodeHandle nh, pnh("~");
  std::string map_file;
  ASSERT_TRUE(pnh.getParam("map_file", map_file));
  LatchedOutputs latched(nh);
  ASSERT_TRUE(ros::service::waitForService("/mapping/compute_corridor", ros::Duration(60.0)));
  ASSERT_TRUE(latched.waitForCellPoints(1000, 30.0)) << "no occupied_cells markers of the loaded map";

  am_msgs::ComputeCorridor srv;
  srv.request.start = pt(-5.6, 0.0, 1.1);
  srv.request.goal = pt(25.6, 0.0, 1.1);
  ASSERT_TRUE(ros::service::call("/mapping/compute_corridor", srv));
  ASSERT_EQ(srv.response.status, am_msgs::ComputeCorridor::Response::SUCCESS) << srv.response.reason;
  const am_msgs::Corridor& c = srv.response.corridor;
  EXPECT_EQ(c.header.frame_id, "map");
  ASSERT_FALSE(c.polyhedra.empty());
  ASSERT_GE(c.path.size(), 2u);
  EXPECT_NEAR(c.path.front().x, -5.6, 1e-9);
  EXPECT_NEAR(c.path.back().x, 25.6, 1e-9);

  // Check against the same map, loaded here with the core library.
  const auto map = am_mapping::OccupancyMap::loadBt(map_file);
  std::vector<am_mapping::Polyhedron> polys;
  for (const auto& pm : c.polyhedra) polys.push_back(fromMsg(pm));
  ASSERT_NO_FATAL_FAILURE(expectNoVoxelInside(*map, polys));
  // The path is inside the corridor and consecutive polyhedra share an inner point.
  ASSERT_NO_FATAL_FAILURE(expectPathInside(c.path, polys));
  expectNeighboursShareAPathPoint(c.path, polys);

  // Latched outputs follow the new corridor.
  EXPECT_TRUE(latched.waitForCorridor(c.polyhedra.size(), 10.0));
  EXPECT_TRUE(latched.waitForPath(c.path.size(), 10.0));

  // Failure statuses come back with reasons.
  srv.request.start = pt(-50.0, 0.0, 1.1);
  ASSERT_TRUE(ros::service::call("/mapping/compute_corridor", srv));
  EXPECT_EQ(srv.response.status, am_msgs::ComputeCorridor::Response::START_OUT_OF_BOUNDS);
  EXPECT_FALSE(srv.response.reason.empty());
  EXPECT_TRUE(srv.response.corridor.polyhedra.empty());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "geb079_corridor_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
