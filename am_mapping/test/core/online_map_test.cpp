// The map built in flight (issue 18): the known-free bubble (markFreeSphere), the frontier
// between known-free and unobserved space, and map snapshots (octreeBytes / fromOctreeBytes)
// that keep free, occupied and unobserved voxels apart.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "am_mapping/frontier.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"

using namespace am_mapping;

namespace {

enum Cell { kUnknown = 0, kFree = 1, kOccupied = 2 };

Cell state(const OccupancyMap& m, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* n = m.tree().search(p.x(), p.y(), p.z());
  return n == nullptr ? kUnknown : m.tree().isNodeOccupied(n) ? kOccupied : kFree;
}

/// A map of [0, 1]^3 at 0.1 m from a tree built here (free: x < 0.5; one occupied voxel).
std::unique_ptr<OccupancyMap> halfFreeCube() {
  octomap::OcTree t(0.1);
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 10; ++z) t.updateNode(0.1 * x + 0.05, 0.1 * y + 0.05, 0.1 * z + 0.05, false);
  t.updateNode(0.45, 0.55, 0.55, true);
  t.updateNode(0.45, 0.55, 0.55, true);
  std::ostringstream out;
  t.writeBinary(out);
  const std::string s = out.str();
  return OccupancyMap::fromOctreeBytes(std::vector<uint8_t>(s.begin(), s.end()), Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Ones());
}

/// A map grown from random clouds: free, occupied and unobserved voxels, pruned leaves too.
std::unique_ptr<OccupancyMap> randomMap(unsigned seed) {
  auto m = std::make_unique<OccupancyMap>(Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 2), 0.1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CloudInsertConfig cfg;
  cfg.max_range = 1.6;
  for (int c = 0; c < 3; ++c) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 400; ++i) pts.emplace_back(1.5 * u(rng), 1.5 * u(rng), 1.0 + 0.9 * u(rng));
    m->insertCloud(pts, Eigen::Vector3d(0.3 * c, 0.0, 1.0), cfg);
  }
  m->markFreeSphere({-1.2, -1.2, 0.5}, 0.45);
  return m;
}

}  // namespace

TEST(FreeBubble, MarksUnobservedVoxelsOnlyAndBumpsTheRevision) {
  OccupancyMap m(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2), 0.1);
  const Eigen::Vector3d c(0.02, -0.01, 0.03);
  CloudInsertConfig cfg;
  cfg.max_range = 3.0;
  m.insertCloud({Eigen::Vector3d(0.3, 0.0, 0.0)}, Eigen::Vector3d(-0.25, 0.0, 0.0), cfg);  // one hit in the sphere
  ASSERT_TRUE(m.isOccupied({0.3, 0.0, 0.0}));
  const std::size_t free_before = [&] {
    std::size_t n = 0;
    for (auto it = m.tree().begin_leafs(); it != m.tree().end_leafs(); ++it) n += !m.tree().isNodeOccupied(*it);
    return n;
  }();
  const uint64_t rev = m.revision();
  const std::size_t marked = m.markFreeSphere(c, 0.5);
  EXPECT_NE(m.revision(), rev);
  // Every voxel centre within 0.5 m, minus those the ray observed already.
  const VoxelGrid g = VoxelGrid::covering(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1), 0.1);
  std::size_t in_sphere = 0;
  for (int64_t i = 0; i < g.numCells(); ++i) {
    const Eigen::Vector3d p = g.centre(g.cellOf(i));
    if ((p - c).norm() > 0.5) {
      if ((p - c).norm() > 0.6) {
        EXPECT_EQ(state(m, p), kUnknown) << p.transpose();
      }
      continue;
    }
    ++in_sphere;
    EXPECT_NE(state(m, p), kUnknown) << p.transpose();
  }
  EXPECT_EQ(marked + free_before + 1, in_sphere);  // the ray's free voxels and its hit all lie inside
  EXPECT_TRUE(m.isOccupied({0.3, 0.0, 0.0}));         // never over an occupied voxel
  EXPECT_EQ(state(m, {0.0, 0.0, 0.0}), kFree);
  // Once more: nothing left to mark, same revision.
  const uint64_t rev2 = m.revision();
  EXPECT_EQ(m.markFreeSphere(c, 0.5), 0u);
  EXPECT_EQ(m.revision(), rev2);
  // A bubble voxel holds one free update: a later hit makes it occupied.
  m.insertCloud({Eigen::Vector3d(0.15, 0.15, 0.15)}, Eigen::Vector3d(-0.05, 0.15, 0.15), cfg);
  EXPECT_TRUE(m.isOccupied({0.15, 0.15, 0.15}));
  EXPECT_EQ(m.markFreeSphere(c, 0.0), 0u);
  EXPECT_EQ(m.markFreeSphere({std::nan(""), 0, 0}, 1.0), 0u);
}

TEST(FreeBubble, VoxelsTheCallerKeepsStayUnobserved) {
  OccupancyMap m(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1), 0.1);
  const Eigen::Vector3d c(0.0, 0.0, 0.0);
  // Keep the half x > 0.2 (say a table the operator knows is there): only the rest is marked.
  const std::size_t marked = m.markFreeSphere(c, 0.5, [](const Eigen::Vector3d& p) { return p.x() > 0.2; });
  EXPECT_GT(marked, 0u);
  EXPECT_EQ(state(m, {0.35, 0.0, 0.0}), kUnknown);
  EXPECT_EQ(state(m, {0.15, 0.0, 0.0}), kFree);
  EXPECT_EQ(state(m, {-0.35, 0.0, 0.0}), kFree);
  EXPECT_EQ(m.markFreeSphere(c, 0.5) > 0u, true);  // without the predicate the kept part is marked now
  EXPECT_EQ(state(m, {0.35, 0.0, 0.0}), kFree);
}

TEST(Frontier, FreeCellsBesideUnobservedOnesInsideTheBounds) {
  const auto m = halfFreeCube();
  const VoxelGrid g = frontierGrid(*m);
  ASSERT_EQ(g.size, Eigen::Vector3i(10, 10, 10));
  // x = 4 is free with unobserved x = 5 beside it: 100 cells, minus the occupied one. x = 0
  // borders the outside of the bounds, which does not count.
  EXPECT_EQ(g.countBlocked(), 99);
  for (int y = 0; y < 10; ++y)
    for (int z = 0; z < 10; ++z) EXPECT_EQ(g.cells[size_t(g.index({4, y, z}))], (y == 5 && z == 5) ? 0 : 1);
  const auto centres = frontierCentres(*m);
  ASSERT_EQ(centres.size(), 99u);
  EXPECT_NEAR(centres.front().x(), 0.45, 1e-9);
  // An empty map and a map without unobserved space have no frontier.
  OccupancyMap empty(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.1);
  EXPECT_EQ(frontierGrid(empty).countBlocked(), 0);
}

TEST(Frontier, EqualsThePerCellDefinitionOnARandomMap) {
  const auto m = randomMap(7);
  const VoxelGrid g = frontierGrid(*m);
  int64_t n = 0;
  for (int64_t i = 0; i < g.numCells(); ++i) {
    const Eigen::Vector3i c = g.cellOf(i);
    bool expected = state(*m, g.centre(c)) == kFree;
    if (expected) {
      bool unknown_neighbour = false;
      for (int a = 0; a < 3; ++a)
        for (int d : {-1, 1}) {
          Eigen::Vector3i nb = c;
          nb(a) += d;
          if (g.inside(nb) && state(*m, g.centre(nb)) == kUnknown) unknown_neighbour = true;
        }
      expected = unknown_neighbour;
    }
    EXPECT_EQ(g.cells[size_t(i)] != 0, expected) << c.transpose();
    n += expected;
  }
  EXPECT_GT(n, 100);
}

TEST(MapSnapshot, RoundTripKeepsFreeOccupiedAndUnobserved) {
  for (unsigned seed : {1u, 2u}) {
    const auto m = randomMap(seed);
    const std::vector<uint8_t> bytes = m->octreeBytes();
    const auto back = OccupancyMap::fromOctreeBytes(bytes, m->boundsMin(), m->boundsMax());
    EXPECT_NE(back->revision(), m->revision());
    EXPECT_DOUBLE_EQ(back->resolution(), m->resolution());
    EXPECT_EQ(back->boundsMin(), m->boundsMin());
    EXPECT_EQ(back->boundsMax(), m->boundsMax());
    const VoxelGrid g = VoxelGrid::covering(m->boundsMin(), m->boundsMax(), m->resolution());
    int counts[3] = {0, 0, 0};
    for (int64_t i = 0; i < g.numCells(); ++i) {
      const Eigen::Vector3d p = g.centre(g.cellOf(i));
      const Cell s = state(*m, p);
      ++counts[s];
      ASSERT_EQ(state(*back, p), s) << p.transpose();
    }
    EXPECT_GT(counts[kUnknown], 0);
    EXPECT_GT(counts[kFree], 0);
    EXPECT_GT(counts[kOccupied], 0);
    EXPECT_EQ(back->numOccupied(), m->numOccupied());
    EXPECT_EQ(back->occupancyGrid()->cells, m->occupancyGrid()->cells);
    EXPECT_EQ(frontierGrid(*back).cells, frontierGrid(*m).cells);
    EXPECT_EQ(back->octreeBytes(), bytes);
  }
  // An empty map round-trips to an empty map.
  OccupancyMap empty(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.2);
  const auto e = OccupancyMap::fromOctreeBytes(empty.octreeBytes(), empty.boundsMin(), empty.boundsMax());
  EXPECT_EQ(e->tree().size(), 0u);
  EXPECT_DOUBLE_EQ(e->resolution(), 0.2);
}

TEST(MapSnapshot, RefusesBadBytesAndBounds) {
  const auto m = randomMap(3);
  std::vector<uint8_t> bytes = m->octreeBytes();
  EXPECT_THROW(OccupancyMap::fromOctreeBytes({}, m->boundsMin(), m->boundsMax()), std::invalid_argument);
  std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + long(bytes.size() / 2));
  try {
    OccupancyMap::fromOctreeBytes(cut, m->boundsMin(), m->boundsMax());
    FAIL() << "a truncated snapshot was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("map snapshot"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OccupancyMap::fromOctreeBytes(bytes, m->boundsMax(), m->boundsMin()), std::invalid_argument);
  std::vector<uint8_t> garbage(bytes.size(), 0xFF);
  EXPECT_THROW(OccupancyMap::fromOctreeBytes(garbage, m->boundsMin(), m->boundsMax()), std::invalid_argument);
}
