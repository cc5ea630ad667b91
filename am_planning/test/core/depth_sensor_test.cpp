// The simulated depth camera and lidar (sim/depth_sensor.h): ray geometry, exact hits on
// axis-aligned and yawed boxes and on voxels against brute-force marching, occlusion, range
// limits, no-return points, noise statistics and determinism, config validation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <utility>

#include "am_planning/sim/depth_sensor.h"

namespace am_planning {
namespace {

am_mapping::BoxObstacle box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double yaw = 0.0) {
  am_mapping::BoxObstacle b;
  b.min = lo;
  b.max = hi;
  b.yaw = yaw;
  return b;
}

/// Distance to the first point along the ray inside any box or occupied voxel, marching in
/// 1 mm steps (the reference castRay() must agree with).
double marchRay(const std::vector<am_mapping::BoxObstacle>& boxes, const am_mapping::VoxelGrid* grid,
                const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) {
  for (double t = 0.0; t <= max_range; t += 1e-3) {
    const Eigen::Vector3d p = o + t * d;
    for (const auto& b : boxes)
      if (b.contains(p)) return t;
    if (grid != nullptr) {
      const Eigen::Vector3i c = grid->cellAt(p);
      if (grid->inside(c) && grid->cells[static_cast<size_t>(grid->index(c))] != 0) return t;
    }
  }
  return std::numeric_limits<double>::infinity();
}

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(DepthSensor, CameraRaysSpanItsFieldOfView) {
  const DepthSensorConfig c = DepthSensorConfig::camera();
  const DepthSensor sensor(c);
  ASSERT_EQ(sensor.directions().size(), 160u * 120u);
  double max_az = 0.0, max_el = 0.0;
  for (const auto& d : sensor.directions()) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_GT(d.x(), 0.0);
    max_az = std::max(max_az, std::abs(std::atan2(d.y(), d.x())));
    max_el = std::max(max_el, std::abs(std::atan2(d.z(), d.x())));
  }
  // Pixel centres lie half a pixel inside the edges of the 87 x 58 degree image.
  EXPECT_LT(max_az, 0.5 * c.h_fov_rad);
  EXPECT_GT(max_az, 0.5 * c.h_fov_rad - 0.02);
  EXPECT_LT(max_el, 0.5 * c.v_fov_rad);
  EXPECT_GT(max_el, 0.5 * c.v_fov_rad - 0.02);
}

TEST(DepthSensor, LidarRaysCoverAllRoundAndItsBeams) {
  const DepthSensorConfig c = DepthSensorConfig::lidar();
  const DepthSensor sensor(c);
  ASSERT_EQ(sensor.directions().size(), 360u * 16u);
  double el_min = 1e9, el_max = -1e9;
  int behind = 0;
  for (const auto& d : sensor.directions()) {
    const double el = std::asin(d.z());
    el_min = std::min(el_min, el);
    el_max = std::max(el_max, el);
    behind += d.x() < -0.5;
  }
  EXPECT_NEAR(el_min, -7.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(el_max, 52.0 * M_PI / 180.0, 1e-9);
  EXPECT_GT(behind, 16 * 100);  // it sees behind itself too
}

TEST(SimulatedWorld, HitsOnAxisAlignedAndYawedBoxesMatchMarching) {
  const std::vector<am_mapping::BoxObstacle> boxes = {box({2, -1, 0}, {2.3, 1, 2}),
                                                      box({-1.5, 1, 0.5}, {-0.5, 2.5, 1.5}, 0.7),
                                                      box({0.5, -3, -0.5}, {1.5, -2, 0.4}, -1.1)};
  const SimulatedWorld world(boxes, nullptr);
  const Eigen::Vector3d o(0.1, 0.2, 1.0);
  EXPECT_DOUBLE_EQ(world.castRay(o, Eigen::Vector3d::UnitX(), 5.0), 1.9);
  std::mt19937 rng(7);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d d = randomUnit(rng);
    const double t = world.castRay(o, d, 5.0);
    const double ref = marchRay(boxes, nullptr, o, d, 5.0);
    if (std::isinf(ref)) {
      // Marching at 1 mm can miss a corner that the exact test grazes.
      if (!std::isinf(t)) {
        EXPECT_LT(t, 5.0 + 1e-9);
      }
      continue;
    }
    ++hits;
    ASSERT_FALSE(std::isinf(t)) << "ray " << d.transpose();
    EXPECT_NEAR(t, ref, 1.5e-3) << "ray " << d.transpose();
  }
  EXPECT_GT(hits, 40);
}

TEST(SimulatedWorld, OriginInsideAnObstacleReturnsZero) {
  const SimulatedWorld world({box({-1, -1, -1}, {1, 1, 1}, 0.3)}, nullptr);
  EXPECT_EQ(world.castRay(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 5.0), 0.0);
}

TEST(SimulatedWorld, VoxelHitsMatchMarching) {
  auto grid = std::make_shared<am_mapping::VoxelGrid>(
      am_mapping::VoxelGrid::covering(Eigen::Vector3d(-3, -3, -1), Eigen::Vector3d(3, 3, 3), 0.1));
  std::mt19937 rng(3);
  std::uniform_int_distribution<int64_t> cell(0, grid->numCells() - 1);
  for (int i = 0; i < 3000; ++i) grid->cells[static_cast<size_t>(cell(rng))] = 1;
  const SimulatedWorld world({}, grid);
  ASSERT_TRUE(world.hasVoxels());
  // From inside the grid, and from outside it (rays enter through its faces).
  const std::pair<Eigen::Vector3d, int> origins[] = {{Eigen::Vector3d(0.03, 0.07, 1.01), 100},
                                                     {Eigen::Vector3d(-4.0, 0.5, 1.0), 20}};
  for (const auto& [o, min_hits] : origins) {
    int hits = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d d = randomUnit(rng);
      const double t = world.castRay(o, d, 5.0);
      const double ref = marchRay({}, grid.get(), o, d, 5.0);
      if (std::isinf(ref) || std::isinf(t)) {
        EXPECT_EQ(std::isinf(ref), std::isinf(t)) << "ray " << d.transpose() << " t " << t << " ref " << ref;
        continue;
      }
      ++hits;
      EXPECT_NEAR(t, ref, 1.5e-3) << "ray " << d.transpose();
    }
    EXPECT_GT(hits, min_hits);
  }
}

TEST(DepthSensor, OcclusionReturnsTheNearSurfaceOnly) {
  // A small box 2 m ahead hides part of a wall 4 m ahead: no returned point lies on the wall
  // behind the small box, and every point lies on one of the two surfaces.
  const am_mapping::BoxObstacle front = box({2.0, -0.3, 0.7}, {2.2, 0.3, 1.3});
  const am_mapping::BoxObstacle wall = box({4.0, -5, -1}, {4.3, 5, 4});
  const SimulatedWorld world({wall, front}, nullptr);
  DepthSensorConfig c = DepthSensorConfig::camera();
  c.no_return_range = 0.0;
  DepthSensor sensor(c);
  Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
  T_W_S.translation() = Eigen::Vector3d(0, 0, 1);
  const SensorFrame f = sensor.scan(T_W_S, world);
  int on_front = 0, on_wall = 0;
  for (const auto& p_S : f.points) {
    const Eigen::Vector3d p = T_W_S * p_S.cast<double>();
    const bool at_front = std::abs(p.x() - 2.0) < 1e-4 && front.contains(p, 1e-4);
    const bool at_wall = std::abs(p.x() - 4.0) < 1e-4;
    ASSERT_TRUE(at_front || at_wall) << p.transpose();
    on_front += at_front;
    on_wall += at_wall;
    if (at_wall) {
      // The wall point's ray passed the small box's front face outside it.
      const Eigen::Vector3d at_2 = T_W_S.translation() + (p - T_W_S.translation()) * (2.0 / 4.0);
      EXPECT_FALSE(front.contains(at_2, -1e-6)) << p.transpose();
    }
  }
  EXPECT_GT(on_front, 100);
  EXPECT_GT(on_wall, 1000);
  EXPECT_EQ(f.hits, static_cast<int>(f.points.size()));
}

TEST(DepthSensor, RangeLimitsAndNoReturnPoints) {
  DepthSensorConfig c = DepthSensorConfig::camera();
  c.h_rays = 8;
  c.v_rays = 6;
  const Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
  {  // nearer than min_range: nothing
    DepthSensor sensor(c);
    const SensorFrame f = sensor.scan(T_W_S, SimulatedWorld({box({0.2, -5, -5}, {0.25, 5, 5})}, nullptr));
    EXPECT_EQ(f.too_near, f.rays);
    EXPECT_TRUE(f.points.empty());
  }
  {  // beyond max_range: no-return points at no_return_range, along each ray
    DepthSensor sensor(c);
    const SensorFrame f = sensor.scan(T_W_S, SimulatedWorld({box({5.5, -50, -50}, {6, 50, 50})}, nullptr));
    EXPECT_EQ(f.no_returns, f.rays);
    ASSERT_EQ(f.points.size(), static_cast<size_t>(f.rays));
    for (size_t i = 0; i < f.points.size(); ++i) {
      EXPECT_NEAR(f.points[i].norm(), c.no_return_range, 1e-5);
      EXPECT_NEAR(f.points[i].cast<double>().normalized().dot(sensor.directions()[i]), 1.0, 1e-6);
    }
  }
  {  // no_return_range 0: such rays return nothing
    c.no_return_range = 0.0;
    DepthSensor sensor(c);
    EXPECT_TRUE(sensor.scan(T_W_S, SimulatedWorld()).points.empty());
  }
}

TEST(DepthSensor, RangeNoiseIsGaussianAndSeeded) {
  DepthSensorConfig c = DepthSensorConfig::camera();
  c.range_noise_std = 0.02;
  const SimulatedWorld world({box({3, -50, -50}, {3.5, 50, 50})}, nullptr);
  const Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
  DepthSensor a(c, 5), b(c, 5), other(c, 6);
  const SensorFrame fa = a.scan(T_W_S, world), fb = b.scan(T_W_S, world), fo = other.scan(T_W_S, world);
  ASSERT_EQ(fa.points.size(), fb.points.size());
  double sum = 0.0, sq = 0.0;
  bool differs = false;
  for (size_t i = 0; i < fa.points.size(); ++i) {
    EXPECT_EQ(fa.points[i], fb.points[i]);
    differs = differs || !(fa.points[i] == fo.points[i]);
    const double true_range = 3.0 / a.directions()[i].x();
    const double err = fa.points[i].cast<double>().norm() - true_range;
    sum += err;
    sq += err * err;
  }
  const double n = static_cast<double>(fa.points.size());
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sq / n), 0.02, 0.001);
  EXPECT_TRUE(differs);
}

TEST(DepthSensor, RotatedPoseSeesInItsOwnFrame) {
  // Yawed by 90 degrees, the camera looks along world +y: the wall at y = 3 is 3 m ahead.
  const SimulatedWorld world({box({-50, 3, -50}, {50, 3.4, 50})}, nullptr);
  DepthSensorConfig c = DepthSensorConfig::camera();
  c.h_rays = 5;
  c.v_rays = 3;
  DepthSensor sensor(c);
  Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
  T_W_S.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const SensorFrame f = sensor.scan(T_W_S, world);
  ASSERT_EQ(f.hits, 15);
  for (const auto& p : f.points) EXPECT_NEAR(p.x(), 3.0, 1e-5);
}

TEST(DepthSensorConfig, ValidateNamesTheBadField) {
  EXPECT_EQ(DepthSensorConfig::camera().validate(), "");
  EXPECT_EQ(DepthSensorConfig::lidar().validate(), "");
  DepthSensorConfig c = DepthSensorConfig::camera();
  c.h_fov_rad = M_PI;
  EXPECT_NE(c.validate().find("h_fov_rad"), std::string::npos);
  c = DepthSensorConfig::camera();
  c.max_range = 0.2;
  EXPECT_NE(c.validate().find("max_range"), std::string::npos);
  c = DepthSensorConfig::camera();
  c.no_return_range = 4.0;
  EXPECT_NE(c.validate().find("no_return_range"), std::string::npos);
  c = DepthSensorConfig::lidar();
  c.v_min_rad = 1.0;
  EXPECT_NE(c.validate().find("v_min_rad"), std::string::npos);
  c = DepthSensorConfig::camera();
  c.h_rays = 0;
  EXPECT_THROW(DepthSensor{c}, std::invalid_argument);
  SensorKind kind;
  EXPECT_TRUE(sensorKindFromName("lidar", &kind));
  EXPECT_EQ(kind, SensorKind::kLidar);
  EXPECT_FALSE(sensorKindFromName("sonar", &kind));
}

}  // namespace
}  // namespace am_planning
