// Unknown space of .bt maps (issue 12): free by default, occupied on request; both ways.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <octomap/OcTree.h>
#include <string>

#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"

using namespace am_mapping;

namespace {

/// A 1 m cube at 0.1 m: x < 0.5 observed (free, one occupied voxel), x > 0.5 never observed.
std::string writeHalfObservedTree() {
  octomap::OcTree t(0.1);
  for (double x = 0.05; x < 0.5; x += 0.1)
    for (double y = 0.05; y < 1.0; y += 0.1)
      for (double z = 0.05; z < 1.0; z += 0.1) t.updateNode(x, y, z, false);
  t.updateNode(0.25, 0.55, 0.55, true);
  t.updateNode(0.25, 0.55, 0.55, true);
  // The far corner is observed too, so the tree's bounding box is the whole cube.
  t.updateNode(0.95, 0.95, 0.95, false);
  const std::string path = "/tmp/am_unknown_space_" + std::to_string(getpid()) + ".bt";
  EXPECT_TRUE(t.writeBinary(path));
  return path;
}

MapSpec cubeSpec(const std::string& file, bool unknown_occupied) {
  MapSpec s;
  s.bounds_min = Eigen::Vector3d::Zero();
  s.bounds_max = Eigen::Vector3d::Ones();
  s.resolution = 0.1;
  s.octomap_file = file;
  s.unknown_occupied = unknown_occupied;
  return s;
}

}  // namespace

TEST(UnknownSpace, FreeByDefaultOccupiedOnRequest) {
  const std::string path = writeHalfObservedTree();
  const Eigen::Vector3d observed_free(0.15, 0.15, 0.15), observed_occ(0.25, 0.55, 0.55), unknown(0.75, 0.45, 0.45);
  const auto free_map = OccupancyMap::fromSpec(cubeSpec(path, false));
  EXPECT_FALSE(free_map->isOccupied(unknown));
  EXPECT_FALSE(free_map->isOccupied(observed_free));
  EXPECT_TRUE(free_map->isOccupied(observed_occ));
  EXPECT_EQ(free_map->numOccupied(), 1u);

  const auto occ_map = OccupancyMap::fromSpec(cubeSpec(path, true));
  EXPECT_TRUE(occ_map->isOccupied(unknown));
  EXPECT_FALSE(occ_map->isOccupied(observed_free));
  EXPECT_FALSE(occ_map->isOccupied({0.95, 0.95, 0.95}));  // observed free, among the unknown
  EXPECT_TRUE(occ_map->isOccupied(observed_occ));
  // Half the cube (5 x 10 x 10) minus the one observed free voxel, plus the occupied one.
  EXPECT_EQ(occ_map->numOccupied(), 500u - 1u + 1u);
  EXPECT_EQ(size_t(occ_map->occupancyGrid()->countBlocked()), occ_map->numOccupied());

  // The same on a map loaded as it is, against its own tree.
  const auto loaded = OccupancyMap::loadBt(path);
  const uint64_t rev = loaded->revision();
  EXPECT_EQ(loaded->markUnknownOccupied(loaded->tree()), 499u);
  EXPECT_NE(loaded->revision(), rev);
  EXPECT_TRUE(loaded->isOccupied(unknown));
  EXPECT_FALSE(loaded->isOccupied(observed_free));
  EXPECT_EQ(loaded->markUnknownOccupied(loaded->tree()), 0u);  // nothing unknown is left
  std::remove(path.c_str());
}

TEST(UnknownSpace, Geb079HasUnknownSpaceInsideItsBounds) {
  // The repository's copy of the real map (test/data), loaded both ways.
  const auto map = OccupancyMap::loadBt(std::string(AM_TEST_DATA_DIR) + "/geb079.bt");
  const std::size_t occupied = map->numOccupied();
  auto marked = std::make_unique<OccupancyMap>(*map);
  const std::size_t unknown = marked->markUnknownOccupied(map->tree());
  EXPECT_GT(unknown, 1000u);
  EXPECT_EQ(marked->numOccupied(), occupied + unknown);
  // Every voxel free in the marked map was observed free in the file.
  const VoxelGrid g = *marked->occupancyGrid();
  int checked = 0;
  for (int64_t i = 0; i < g.numCells() && checked < 2000; i += 97) {
    const Eigen::Vector3d c = g.centre(g.cellOf(i));
    if (g.cells[size_t(i)]) continue;
    ++checked;
    const octomap::OcTreeNode* n = map->tree().search(c.x(), c.y(), c.z());
    ASSERT_NE(n, nullptr) << "free in the marked map but never observed at " << c.transpose();
    EXPECT_FALSE(map->tree().isNodeOccupied(n));
  }
  EXPECT_GT(checked, 100);
}

TEST(UnknownSpace, MarkedOccupiedNearAPointOnlyWhereNeverObservedAndNotNearTheKeptPoint) {
  const std::string path = writeHalfObservedTree();
  auto map = OccupancyMap::loadBt(path);
  std::remove(path.c_str());
  const Eigen::Vector3d centre(0.45, 0.45, 0.45), keep(0.85, 0.45, 0.45);
  const std::size_t marked = map->markUnknownOccupiedNear(centre, 0.3, keep, 0.15);
  EXPECT_GT(marked, 0u);
  EXPECT_FALSE(map->isOccupied(Eigen::Vector3d(0.35, 0.45, 0.45)));  // observed free stays free
  EXPECT_TRUE(map->isOccupied(Eigen::Vector3d(0.65, 0.45, 0.45)));   // unknown, near: occupied
  EXPECT_FALSE(map->isOccupied(Eigen::Vector3d(0.95, 0.45, 0.45)));  // unknown, far: still free
  EXPECT_FALSE(map->isOccupied(Eigen::Vector3d(0.75, 0.45, 0.45)));  // unknown, near the kept point
  EXPECT_EQ(map->markUnknownOccupiedNear(centre, 0.3, keep, 0.15), 0u);  // nothing unknown left there
}

TEST(UnknownSpace, TheViewWithUnknownOccupiedNearAPointIsTheMarkedCopyWithoutCopyingTheTree) {
  const std::string path = writeHalfObservedTree();
  auto map = OccupancyMap::loadBt(path);
  std::remove(path.c_str());
  const Eigen::Vector3d centre(0.45, 0.45, 0.45), keep(0.85, 0.45, 0.45);
  const uint64_t before = map->revision();
  const std::size_t occupied_before = map->numOccupied();
  OccupancyMap marked(*map);
  ASSERT_GT(marked.markUnknownOccupiedNear(centre, 0.3, keep, 0.15), 0u);
  const auto view = map->withUnknownOccupiedNear(centre, 0.3, keep, 0.15);
  // Every answer the planner asks for is the marked copy's.
  const auto a = marked.occupancyGrid(), b = view->occupancyGrid();
  ASSERT_EQ(a->size, b->size);
  EXPECT_EQ(a->cells, b->cells);
  EXPECT_EQ(marked.surfaceGrid()->cells, view->surfaceGrid()->cells);
  for (int64_t i = 0; i < a->numCells(); ++i) {
    const Eigen::Vector3d c = a->centre(a->cellOf(i));
    ASSERT_EQ(view->isOccupied(c), marked.isOccupied(c)) << c.transpose();
    ASSERT_NEAR(view->distanceToObstacle(c, 1.0), marked.distanceToObstacle(c, 1.0), 1e-12) << c.transpose();
  }
  EXPECT_EQ(view->blockedGrid()->cells, map->blockedGrid()->cells);  // unknown is blocked either way
  EXPECT_FALSE(view->exactGeometry());
  EXPECT_NE(view->revision(), before);
  // The map itself is unchanged, and a copy of the view written to leaves the map alone.
  EXPECT_EQ(map->revision(), before);
  EXPECT_EQ(map->numOccupied(), occupied_before);
  EXPECT_FALSE(map->isOccupied(Eigen::Vector3d(0.65, 0.45, 0.45)));
  OccupancyMap written(*view);
  written.markFreeSphere(Eigen::Vector3d(1.5, 1.5, 1.5), 0.3);
  EXPECT_TRUE(written.isOccupied(Eigen::Vector3d(0.65, 0.45, 0.45)));
  EXPECT_EQ(map->numOccupied(), occupied_before);
  // Nothing unknown near the point: the view is the map, revision included.
  const auto same = map->withUnknownOccupiedNear(Eigen::Vector3d(0.35, 0.45, 0.45), 0.05, keep, 0.0);
  EXPECT_EQ(same->revision(), before);
  EXPECT_EQ(same->occupancyGrid()->cells, map->occupancyGrid()->cells);
}

TEST(UnknownSpace, TheViewWithOccupiedGrownBlocksTheCubeAroundEveryOccupiedCellExceptNearTheKeptPoint) {
  // Occupied cells of a fresh 2 m map: one alone, one near the kept point.
  OccupancyMap map(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(2.0), 0.1);
  BoxObstacle a, b;
  a.min = Eigen::Vector3d(0.5, 0.5, 0.5);
  a.max = Eigen::Vector3d(0.6, 0.6, 0.6);
  b.min = Eigen::Vector3d(1.5, 1.5, 1.5);
  b.max = Eigen::Vector3d(1.6, 1.6, 1.6);
  map.addBox(a);
  map.addBox(b);
  const uint64_t before = map.revision();
  const Eigen::Vector3d keep(1.55, 1.55, 1.55);
  const auto view = map.withOccupiedGrown(1, keep, 0.3);
  const auto grid = view->occupancyGrid();
  int grown = 0;
  for (int64_t i = 0; i < grid->numCells(); ++i) {
    const Eigen::Vector3i c = grid->cellOf(i);
    const Eigen::Vector3d p = grid->centre(c);
    // Within one cell per axis of the lone cell (the 3 x 3 x 3 cube): occupied; else as the map.
    const bool in_cube = ((p - Eigen::Vector3d::Constant(0.55)).cwiseAbs().array() < 0.15).all();
    const bool expected = in_cube || map.isOccupied(p);
    ASSERT_EQ(bool(grid->cells[std::size_t(i)]), expected) << p.transpose();
    ASSERT_EQ(view->isOccupied(p), expected) << p.transpose();
    grown += expected && !map.isOccupied(p);
  }
  EXPECT_EQ(grown, 26);  // the lone cell's 26 neighbours; none around the cell near the kept point
  EXPECT_FALSE(view->isOccupied(Eigen::Vector3d(1.45, 1.55, 1.55)));
  EXPECT_FALSE(view->exactGeometry());
  EXPECT_EQ(map.revision(), before);  // the map itself is unchanged
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(0.45, 0.55, 0.55)));
  // Two cells: the 5 x 5 x 5 cube holds (ball of radius 2 sqrt(3) cells: at least the cube).
  const auto wide = map.withOccupiedGrown(2, keep, 0.3);
  EXPECT_TRUE(wide->isOccupied(Eigen::Vector3d(0.35, 0.35, 0.35)));
  EXPECT_TRUE(wide->isOccupied(Eigen::Vector3d(0.25, 0.55, 0.55)));   // 3 cells: within the ball
  EXPECT_FALSE(wide->isOccupied(Eigen::Vector3d(0.15, 0.55, 0.55)));  // 4 cells: beyond it
}
