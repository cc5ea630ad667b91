// The map-change guard's core: the first contact of a trajectory's hull with occupied voxels,
// and the braking trajectory to rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "am_planning/safety/map_guard.h"
#include "am_planning/safety/trajectory_audit.h"
#include "test_trajectories.h"

using namespace am_planning;

TEST(MapGuard, FindsTheFirstContactOfTheHullWithNewVoxels) {
  const RobotConfig robot;
  am_mapping::OccupancyMap map(Eigen::Vector3d(-3, -3, -1), Eigen::Vector3d(3, 3, 3), 0.1);
  const CoupledTrajectory traj = moveX(Eigen::Vector3d(-2, 0, 1), 3.0, 6.0);  // to x = 1
  EXPECT_FALSE(firstMapCollision(robot, traj, 0.0, 6.0, map).collides);
  // A wall across the path at x in [0, 0.2]: contact when the hull's front (the end-effector
  // reaching forward) is within the 3 cm margin of it.
  auto front = [&](double t) {
    double x = -1e9;
    for (const auto& p : robotHullWorld(robot, traj.sample(robot, t))) x = std::max(x, p.x());
    return x;
  };
  am_mapping::BoxObstacle wall;
  wall.min = Eigen::Vector3d(0.0, -1.0, 0.0);
  wall.max = Eigen::Vector3d(0.2, 1.0, 2.0);
  map.addBox(wall);
  const MapCollision c = firstMapCollision(robot, traj, 0.0, 6.0, map);
  ASSERT_TRUE(c.collides);
  EXPECT_GE(front(c.t), -0.03 - 1e-9);
  EXPECT_LT(front(c.t - 0.02), -0.03);  // the sample before did not touch yet
  EXPECT_NEAR(c.voxel.x(), -0.03, 1e-9);  // the map is exact: the wall's face, grown by the margin
  // The same wall as voxels only (the map rebuilt from its octree is not exact): the same
  // first contact, with the voxel it meets.
  const auto voxels = am_mapping::OccupancyMap::fromOctreeBytes(map.octreeBytes(), map.boundsMin(), map.boundsMax());
  const MapCollision cv = firstMapCollision(robot, traj, 0.0, 6.0, *voxels);
  ASSERT_TRUE(cv.collides);
  EXPECT_NEAR(cv.t, c.t, 1e-9);
  EXPECT_NEAR(cv.voxel.x(), 0.05, 1e-9);
  // The part already flown is not checked: from after the wall, nothing.
  EXPECT_FALSE(firstMapCollision(robot, moveX(Eigen::Vector3d(0.6, 0, 1), 1.0, 3.0), 0.0, 3.0, map).collides);
  // A wall above the path is no contact.
  am_mapping::OccupancyMap high(Eigen::Vector3d(-3, -3, -1), Eigen::Vector3d(3, 3, 3), 0.1);
  wall.min.z() = 1.5;
  high.addBox(wall);
  EXPECT_FALSE(firstMapCollision(robot, traj, 0.0, 6.0, high).collides);
}

TEST(MapGuard, BrakesToRestWithinTheLimitsContinuously) {
  DynamicLimits limits;  // 1.5 m/s, 1 m/s^2 per axis
  for (const Eigen::Vector3d& v0 : {Eigen::Vector3d(1.2, 0.0, -0.5), Eigen::Vector3d(-0.3, 1.4, 0.2),
                                    Eigen::Vector3d(0.0, 0.0, 0.0)}) {
    CoupledState s;
    s.position = Eigen::Vector3d(0.5, -1.0, 1.2);
    s.velocity = v0;
    s.acceleration = Eigen::Vector3d(0.4, -0.2, 0.1);
    s.yaw = 0.3;
    s.yaw_rate = 0.08;
    s.joints = Eigen::Vector2d(0.8, -0.5);
    s.joint_rates = Eigen::Vector2d(-0.15, 0.1);
    const CoupledTrajectory b = brakingTrajectory(s, limits);
    const double T = b.duration();
    ASSERT_GT(T, 0.0);
    const RobotConfig robot;
    const CoupledState a = b.sample(robot, 0.0), e = b.sample(robot, T);
    EXPECT_LT((a.position - s.position).norm(), 1e-12);
    EXPECT_LT((a.velocity - s.velocity).norm(), 1e-12);
    EXPECT_LT((a.acceleration - s.acceleration).norm(), 1e-12);
    EXPECT_NEAR(a.yaw_rate, s.yaw_rate, 1e-12);
    EXPECT_LT((a.joint_rates - s.joint_rates).norm(), 1e-12);
    EXPECT_LT(e.velocity.norm(), 1e-9);
    EXPECT_LT(e.acceleration.norm(), 1e-9);
    EXPECT_NEAR(e.yaw_rate, 0.0, 1e-12);
    EXPECT_LT(e.joint_rates.norm(), 1e-12);
    for (int k = 0; k <= 200; ++k) {
      const CoupledState x = b.sample(robot, T * k / 200.0);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(x.acceleration(i)), limits.a_max(i) + 1e-6) << "axis " << i;
      EXPECT_LE(std::abs(x.yaw_rate), limits.yaw_rate_max + 1e-9);
      EXPECT_LE(x.joint_rates.cwiseAbs().maxCoeff(), limits.joint_rate_max.maxCoeff() + 1e-9);
    }
    // Not needlessly long: a stop from 1.5 m/s within 1 m/s^2 takes ~2.25 s with this profile.
    EXPECT_LT(T, 1.5 * 1.5 / 1.0 * 1.2 + 0.5);
  }
}
