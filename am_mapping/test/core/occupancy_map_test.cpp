#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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

TEST(OccupancyMap, YawedBoxVoxelsAreExactlyTheCubesItTouches) {
  for (double yaw : {0.3, 0.785398, 1.2, -0.5}) {
    const double res = 0.05;
    MapSpec spec = emptySpec(res);
    const BoxObstacle box{{-1.0, -0.4, 0.0}, {1.0, 0.4, 1.0}, yaw};
    spec.boxes.push_back(box);
    const auto map = OccupancyMap::fromSpec(spec);
    // A voxel is occupied exactly when its cube shares a volume with the box: checked for
    // random points against an independent test (dense sampling of the cube).
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), 0.5 + 0.6 * u(rng));
      const Eigen::Vector3d lo = (p / res).array().floor().matrix() * res;
      bool touched = false;
      const int n = 8;
      for (int z = 0; z <= n && !touched; ++z)
        for (int y = 0; y <= n && !touched; ++y)
          for (int x = 0; x <= n && !touched; ++x)
            touched = box.contains(lo + Eigen::Vector3d(x + 0.01, y + 0.01, z + 0.01) * (res * 0.98 / n));
      // Sampling can miss a sliver of overlap thinner than res / n, never invent one.
      if (touched) {
        EXPECT_TRUE(map->isOccupied(p)) << p.transpose();
      }
      if (map->isOccupied(p)) {
        EXPECT_LE(box.distance(lo + Eigen::Vector3d::Constant(0.5 * res)), std::sqrt(3.0) * 0.5 * res + 1e-9);
      }
    }
    EXPECT_EQ(map->boxes().size(), 1u);
  }
}

TEST(OccupancyMap, RasterizationCoversRandomBoxesConservatively) {
  // Random sizes, offsets and yaws, never grid-aligned: every point of the box lies in an
  // occupied voxel (dense samples of the volume and of the faces), and every occupied voxel
  // touches the box (its centre is within half a voxel diagonal of it).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const double res = trial % 3 == 0 ? 0.08 : 0.1;
    MapSpec spec = emptySpec(res);
    const Eigen::Vector3d c(-1.5 + 3.0 * u(rng), -2.5 + 5.0 * u(rng), 0.2 + 2.0 * u(rng));
    const Eigen::Vector3d half(0.03 + 0.6 * u(rng), 0.03 + 0.6 * u(rng), 0.03 + 0.6 * u(rng));
    const double yaw = trial % 4 == 0 ? 0.0 : -M_PI + 2.0 * M_PI * u(rng);
    const BoxObstacle box{c - half, c + half, yaw};
    spec.boxes.push_back(box);
    const auto map = OccupancyMap::fromSpec(spec);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    auto world = [&](const Eigen::Vector3d& local) {  // box-local offset -> map frame
      return Eigen::Vector3d(c.x() + cy * local.x() - sy * local.y(), c.y() + sy * local.x() + cy * local.y(),
                             c.z() + local.z());
    };
    int outside_bounds = 0;
    for (int i = 0; i < 4000; ++i) {
      // Inside (shrunk by 1 um so a point never sits on a voxel face the box only touches).
      Eigen::Vector3d l(u(rng) * 2 - 1, u(rng) * 2 - 1, u(rng) * 2 - 1);
      if (i % 2) l(i % 3) = (i % 4 < 2) ? 1.0 : -1.0;  // on a face
      const Eigen::Vector3d p = world(l.cwiseProduct(half - Eigen::Vector3d::Constant(1e-6)));
      if (!map->inBounds(p)) {
        ++outside_bounds;
        continue;
      }
      ASSERT_TRUE(map->isOccupied(p)) << "trial " << trial << " point " << p.transpose() << " yaw " << yaw;
    }
    EXPECT_LT(outside_bounds, 4000);
    const double half_diag = std::sqrt(3.0) * 0.5 * res;
    for (const auto& v : map->occupiedVoxelCentres())
      ASSERT_LE(box.distance(v), half_diag + 1e-9) << "trial " << trial << " voxel " << v.transpose();
  }
}

TEST(OccupancyMap, OverlappingCellsExcludeTouchingFaces) {
  int a = 0, b = 0;
  overlappingCells(0.0, 0.6, 0.1, &a, &b);
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 5);
  overlappingCells(-0.04, 0.61, 0.1, &a, &b);
  EXPECT_EQ(a, -1);
  EXPECT_EQ(b, 6);
}

TEST(OccupancyMap, ResampledBtLeavesAreCoveredConservatively) {
  // A .bt at 0.1 m resampled onto a 0.08 m map: every voxel that shares a volume with an
  // occupied leaf is occupied (centre-in-leaf sampling would leave slivers free).
  MapSpec fine = emptySpec(0.1);
  fine.boxes.push_back({{0.0, 0.0, 0.0}, {0.3, 0.2, 0.1}, 0.0});
  const auto src = OccupancyMap::fromSpec(fine);
  char tmpl[] = "/tmp/am_resample_XXXXXX";
  const int fd = mkstemp(tmpl);
  ASSERT_GE(fd, 0);
  close(fd);
  const std::string path = std::string(tmpl) + ".bt";
  ASSERT_TRUE(src->saveBt(path));
  MapSpec spec = emptySpec(0.08);
  spec.octomap_file = path;
  const auto map = OccupancyMap::fromSpec(spec);
  std::remove(path.c_str());
  std::remove(tmpl);
  // Cells overlapping x in [0, 0.3]: -0.0..0.32 -> k 0..3; y [0, 0.2]: k 0..2; z [0, 0.1]: k 0..1.
  EXPECT_EQ(map->numOccupied(), 4u * 3u * 2u);
  for (double x = 0.001; x < 0.3; x += 0.01)
    for (double y = 0.001; y < 0.2; y += 0.01) EXPECT_TRUE(map->isOccupied({x, y, 0.099}));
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
  const auto map = OccupancyMap::loadBt(std::string(AM_TEST_DATA_DIR) + "/geb079.bt");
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
  // the range, three clouds in turn from three origins into one growing map (the marking
  // volume is reused, the tree updated cloud by cloud): the tree must equal
  // OcTree::insertPointCloud's, voxel by voxel, after each.
  std::mt19937 rng(17);
  std::normal_distribution<double> n01;
  OccupancyMap map({-12, -12, -12}, {12, 12, 12}, 0.1);
  octomap::OcTree ref(0.1);
  CloudInsertConfig cfg;
  cfg.max_range = 4.0;
  const Eigen::Vector3d origins[] = {{0.05, -0.02, 0.01}, {1.33, 0.71, -0.4}, {0.05, -0.02, 0.01}};
  for (const Eigen::Vector3d& origin : origins) {
    std::vector<Eigen::Vector3d> pts;
    octomap::Pointcloud pc;
    std::set<std::tuple<long, long, long>> used;
    while (pts.size() < 3000) {
      Eigen::Vector3d d(n01(rng), n01(rng), n01(rng));
      const Eigen::Vector3d p = origin + d.normalized() * (1.0 + 5.0 * std::abs(n01(rng)));
      const auto cell = std::make_tuple(std::lround(std::floor(p.x() / 0.1)), std::lround(std::floor(p.y() / 0.1)),
                                        std::lround(std::floor(p.z() / 0.1)));
      if (!used.insert(cell).second) continue;
      pts.push_back(p);
      pc.push_back(float(p.x()), float(p.y()), float(p.z()));
    }
    map.insertCloud(pts, origin, cfg);
    ref.insertPointCloud(pc, octomap::point3d(float(origin.x()), float(origin.y()), float(origin.z())), 4.0, false, false);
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
}

TEST(MapSpec, NonFiniteOrHugeInputIsRefused) {
  // Found by the reader fuzz harness (make sanitize): a box at 1e309 overflowed the voxel
  // index conversion. Non-finite numbers and maps too large to hold are refused by validate().
  MapSpec spec;
  spec.boxes.push_back({{0, 0, 0}, {std::numeric_limits<double>::infinity(), 1, 1}, 0.0});
  EXPECT_NE(spec.validate().find("must be finite"), std::string::npos) << spec.validate();
  EXPECT_THROW(OccupancyMap::fromSpec(spec), std::invalid_argument);
  spec.boxes = {{{0, 0, 0}, {1, 1, 1}, std::nan("")}};
  EXPECT_NE(spec.validate().find("must be finite"), std::string::npos);
  spec.boxes = {{{-1e300, -1e300, -1e300}, {1e300, 1e300, 1e300}, 0.0}};
  EXPECT_EQ(spec.validate(), "");
  EXPECT_GT(OccupancyMap::fromSpec(spec)->numOccupied(), 0u);  // clipped to the bounds, no overflow
  spec.boxes.clear();
  spec.resolution = 1e-4;
  EXPECT_NE(spec.validate().find("exceed the limit"), std::string::npos) << spec.validate();
  spec.resolution = std::numeric_limits<double>::infinity();
  EXPECT_NE(spec.validate(), "");
  spec.resolution = 0.1;
  spec.bounds_max.x() = std::nan("");
  EXPECT_NE(spec.validate().find("finite"), std::string::npos);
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
