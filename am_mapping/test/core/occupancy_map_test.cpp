#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <tuple>
#include <unistd.h>

#include <octomap/OcTree.h>

#include "am_mapping/bt_check.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"

using namespace am_mapping;

namespace {

MapSpec emptySpec(double res = 0.1) {
  MapSpec s;
  s.resolution = res;
  return s;
}

}  // namespace

TEST(OccupancyMap, AxisAlignedBoxVolumeIsExact) {
  MapSpec spec = emptySpec();
  // S1's wall, clipped by the bounds at z = -0.5: 6 x 24 x 17 voxels.
  spec.boxes.push_back({{0.0, -1.2, -0.6}, {0.6, 1.2, 1.2}, 0.0});
  const auto map = OccupancyMap::fromSpec(spec);
  EXPECT_EQ(map->numOccupied(), 6u * 24u * 17u);
  EXPECT_EQ(map->occupiedVoxelCentres().size(), 6u * 24u * 17u);
  EXPECT_TRUE(map->isOccupied({0.3, 0.0, 0.5}));
  EXPECT_FALSE(map->isOccupied({0.65, 0.0, 0.5}));
  EXPECT_FALSE(map->isOccupied({0.3, 0.0, 1.25}));
  EXPECT_EQ(map->occupancyGrid()->countBlocked(), int64_t(6 * 24 * 17));
}

TEST(OccupancyMap, YawedBoxMatchesItsVolumeAndShape) {
  for (double yaw : {0.3, 0.785398, 1.2, -0.5}) {
    MapSpec spec = emptySpec(0.05);
    const BoxObstacle box{{-1.0, -0.4, 0.0}, {1.0, 0.4, 1.0}, yaw};
    spec.boxes.push_back(box);
    const auto map = OccupancyMap::fromSpec(spec);
    const double vol = double(map->numOccupied()) * std::pow(0.05, 3);
    EXPECT_NEAR(vol, 2.0 * 0.8 * 1.0, 0.03 * 1.6) << "yaw " << yaw;
    for (const auto& c : map->occupiedVoxelCentres()) ASSERT_TRUE(box.contains(c, 1e-9)) << c.transpose();
    // Every voxel centre inside the rotated box is occupied.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), 0.5 + 0.4 * u(rng));
      const Eigen::Vector3d c = ((p / 0.05).array().floor() + 0.5).matrix() * 0.05;
      EXPECT_EQ(map->isOccupied(p), box.contains(c)) << p.transpose();
    }
  }
}

TEST(OccupancyMap, DistanceToObstacleMatchesTheBox) {
  MapSpec spec = emptySpec();
  spec.boxes.push_back({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.0});
  const auto map = OccupancyMap::fromSpec(spec);
  EXPECT_NEAR(map->distanceToObstacle({1.5, 0.5, 0.5}), 0.5, 1e-6);
  EXPECT_NEAR(map->distanceToObstacle({1.3, 1.4, 0.5}), 0.5, 1e-6);
  EXPECT_DOUBLE_EQ(map->distanceToObstacle({0.5, 0.5, 0.5}), 0.0);
  EXPECT_NEAR(map->distanceToObstacle({-2.0, 0.5, 0.5}, 1.0), 1.0, 1e-9);  // capped
}

TEST(OccupancyMap, DistanceToObstacleIsExactOnRandomMaps) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    MapSpec spec = emptySpec();
    spec.bounds_min = {-1.5, -1.5, -1.0};
    spec.bounds_max = {1.5, 1.5, 1.0};
    for (int b = 0; b < 4; ++b) {
      const Eigen::Vector3d c(u(rng), u(rng), u(rng));
      spec.boxes.push_back({c - Eigen::Vector3d::Constant(0.15), c + Eigen::Vector3d::Constant(0.15), u(rng)});
    }
    const auto map = OccupancyMap::fromSpec(spec);
    const auto occ = map->occupiedVoxelCentres();
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d p(1.4 * u(rng), 1.4 * u(rng), 0.9 * u(rng));
      double best = 0.8;
      for (const auto& c : occ)
        best = std::min(best, ((p - c).cwiseAbs().array() - 0.05).max(0.0).matrix().norm());
      ASSERT_NEAR(map->distanceToObstacle(p, 0.8), best, 1e-9) << "trial " << trial << " p " << p.transpose();
    }
  }
}

TEST(OccupancyMap, InflationIsExactAndSymmetric) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {1.4, 1.2, 1.0}, 0.1);
    std::bernoulli_distribution occ(0.02 + 0.01 * (trial % 5));
    for (auto& c : g.cells) c = occ(rng) ? 1 : 0;
    const double radius = 0.05 + 0.03 * trial;
    const VoxelGrid infl = inflate(g, radius);
    for (int64_t i = 0; i < g.numCells(); ++i) {
      const Eigen::Vector3d p = g.centre(g.cellOf(i));
      bool near = false;
      for (int64_t j = 0; j < g.numCells() && !near; ++j)
        near = g.cells[size_t(j)] && (g.centre(g.cellOf(j)) - p).norm() <= radius + 1e-9;
      ASSERT_EQ(infl.cells[size_t(i)] != 0, near) << "trial " << trial << " cell " << g.cellOf(i).transpose();
    }
  }
}

TEST(OccupancyMap, SurfaceCellsHaveAFreeNeighbour) {
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {1.0, 1.0, 1.0}, 0.1);
  for (int z = 2; z < 8; ++z)
    for (int y = 2; y < 8; ++y)
      for (int x = 2; x < 8; ++x) g.cells[size_t(g.index({x, y, z}))] = 1;
  const VoxelGrid s = surfaceCells(g);
  EXPECT_EQ(s.countBlocked(), 6 * 6 * 6 - 4 * 4 * 4);
}

TEST(OccupancyMap, CloudInsertionRayCastsWithMaxRange) {
  OccupancyMap map({-6, -6, -6}, {6, 6, 6}, 0.1);
  std::vector<Eigen::Vector3d> pts;
  for (double y = -0.5; y <= 0.5; y += 0.02)
    for (double z = -0.5; z <= 0.5; z += 0.02) {
      pts.emplace_back(3.0, y, z);   // a wall at 3 m
      pts.emplace_back(-5.5, y, z);  // beyond the 5 m range: clears, never occupies
    }
  const uint64_t rev = map.revision();
  CloudInsertConfig cfg;
  cfg.max_range = 5.0;
  map.insertCloud(pts, Eigen::Vector3d::Zero(), cfg);
  EXPECT_NE(map.revision(), rev);
  EXPECT_TRUE(map.isOccupied({3.0, 0.0, 0.0}));
  EXPECT_FALSE(map.isOccupied({1.5, 0.0, 0.0}));
  EXPECT_FALSE(map.isOccupied({-5.5, 0.0, 0.0}));
  // Free space is known along the beams, also for the truncated ones.
  const auto* node = map.tree().search(1.5, 0.0, 0.0);
  ASSERT_NE(node, nullptr);
  EXPECT_NE(map.tree().search(-4.0, 0.0, 0.0), nullptr);
  EXPECT_EQ(map.tree().search(-5.4, 0.0, 0.0), nullptr);
  // Downsampling: one voxel-grid cell per 0.1 m, so about 11 x 11 occupied voxels.
  EXPECT_LE(map.numOccupied(), 14u * 14u);
  EXPECT_GE(map.numOccupied(), 10u * 10u);
  map.clear();
  EXPECT_EQ(map.numOccupied(), 0u);
}

TEST(OccupancyMap, SaveAndLoadBtRoundTrip) {
  MapSpec spec = emptySpec();
  spec.boxes.push_back({{0.0, -1.0, 0.0}, {0.5, 1.0, 1.0}, 0.2});
  const auto map = OccupancyMap::fromSpec(spec);
  const std::string path = "/tmp/am_mapping_roundtrip_" + std::to_string(::getpid()) + ".bt";
  ASSERT_TRUE(map->saveBt(path));
  const auto back = OccupancyMap::loadBt(path);
  EXPECT_EQ(back->numOccupied(), map->numOccupied());
  for (const auto& c : map->occupiedVoxelCentres()) EXPECT_TRUE(back->isOccupied(c));
  std::remove(path.c_str());
  EXPECT_THROW(OccupancyMap::loadBt("/nonexistent/x.bt"), std::runtime_error);
}

TEST(OccupancyMap, LoadsGeb079) {
  const auto map = OccupancyMap::loadBt(std::string(AM_SHARED_DIR) + "/data/geb079.bt");
  EXPECT_DOUBLE_EQ(map->resolution(), 0.08);
  const Eigen::Vector3d ext = map->boundsMax() - map->boundsMin();
  EXPECT_NEAR(ext.x(), 39.0, 1.5);
  EXPECT_NEAR(ext.y(), 15.0, 1.5);
  EXPECT_NEAR(ext.z(), 3.0, 1.0);
  EXPECT_GT(map->numOccupied(), 1000u);
  EXPECT_EQ(size_t(map->occupancyGrid()->countBlocked()), map->numOccupied());
}

TEST(OccupancyMap, CopyKeepsContentAndRevision) {
  MapSpec spec = emptySpec();
  spec.boxes.push_back({{0.0, 0.0, 0.0}, {0.3, 0.3, 0.3}, 0.0});
  const auto map = OccupancyMap::fromSpec(spec);
  OccupancyMap copy(*map);
  EXPECT_EQ(copy.revision(), map->revision());
  EXPECT_EQ(copy.numOccupied(), 27u);
  copy.addBox({{1.0, 1.0, 1.0}, {1.3, 1.3, 1.3}, 0.0});
  EXPECT_NE(copy.revision(), map->revision());
  EXPECT_EQ(map->numOccupied(), 27u);
}

TEST(OccupancyMap, CloudInsertionMatchesOctomapsOwn) {
  // Points one per voxel-grid cell (the filter then keeps them as they are), some beyond
  // the range: the tree must equal OcTree::insertPointCloud's, voxel by voxel.
  std::mt19937 rng(17);
  std::normal_distribution<double> n01;
  std::vector<Eigen::Vector3d> pts;
  octomap::Pointcloud pc;
  std::set<std::tuple<long, long, long>> used;
  while (pts.size() < 3000) {
    Eigen::Vector3d d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d p = d.normalized() * (1.0 + 5.0 * std::abs(n01(rng)));
    const auto cell = std::make_tuple(std::lround(std::floor(p.x() / 0.1)), std::lround(std::floor(p.y() / 0.1)),
                                      std::lround(std::floor(p.z() / 0.1)));
    if (!used.insert(cell).second) continue;
    pts.push_back(p);
    pc.push_back(float(p.x()), float(p.y()), float(p.z()));
  }
  const Eigen::Vector3d origin(0.05, -0.02, 0.01);
  OccupancyMap map({-12, -12, -12}, {12, 12, 12}, 0.1);
  CloudInsertConfig cfg;
  cfg.max_range = 4.0;
  map.insertCloud(pts, origin, cfg);
  octomap::OcTree ref(0.1);
  ref.insertPointCloud(pc, octomap::point3d(0.05f, -0.02f, 0.01f), 4.0, false, false);
  size_t compared = 0;
  for (auto it = ref.begin_leafs(16), end = ref.end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* ours = map.tree().search(it.getKey());
    ASSERT_NE(ours, nullptr);
    EXPECT_NEAR(ours->getLogOdds(), it->getLogOdds(), 1e-4);
    ++compared;
  }
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* theirs = ref.search(it.getKey());
    ASSERT_NE(theirs, nullptr);
    EXPECT_NEAR(theirs->getLogOdds(), it->getLogOdds(), 1e-4);
  }
  EXPECT_GT(compared, 10000u);
}

TEST(OccupancyMap, CorruptedBtFilesAreRefusedBeforeOctomapReadsThem) {
  // Found by am_fuzz_readers: octomap's reader expands corrupted node bits past the end of the
  // file until memory runs out. checkBtFile walks the records first.
  OccupancyMap m(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 0.1);
  BoxObstacle b;
  b.min = Eigen::Vector3d(-0.3, -0.2, 0.0);
  b.max = Eigen::Vector3d(0.4, 0.3, 0.5);
  m.addBox(b);
  const std::string path = ::testing::TempDir() + "/am_bt_check.bt";
  ASSERT_TRUE(m.saveBt(path));
  EXPECT_EQ(checkBtFile(path), "");
  EXPECT_EQ(OccupancyMap::loadBt(path)->numOccupied(), m.numOccupied());
  std::ifstream in(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t data = good.find("data\n") + 5;
  auto refused = [&](const std::string& bytes, const std::string& part) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    const std::string why = checkBtFile(path);
    EXPECT_NE(why.find(part), std::string::npos) << why;
    EXPECT_THROW(OccupancyMap::loadBt(path), std::runtime_error);
  };
  refused(good.substr(0, good.size() - 3), "truncated");
  std::string all_inner = good.substr(0, data) + std::string(64, '\xff');  // every child "inner"
  refused(all_inner, "truncated or deeper than 16 levels");
  std::string wrong_size = good;
  wrong_size.replace(wrong_size.find("size "), 5, "size 1");  // "size 1<N>": more than the records hold
  refused(wrong_size, "the header says");
  refused("# Octomap OcTree binary file\nid OcTree\nsize 3\nres -1\ndata\n", "incomplete header");
  refused("not an octomap\n", "not an OctoMap binary file");
}
