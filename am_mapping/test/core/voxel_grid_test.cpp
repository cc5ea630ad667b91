// Free-space components of voxel grids (FreeComponents, labelFreeComponents) against a
// brute-force 26-connected flood fill.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "am_mapping/voxel_grid.h"

using namespace am_mapping;

namespace {

// Reference: flood fill from every unlabelled free cell in linear order.
std::vector<int> floodLabels(const VoxelGrid& g, std::vector<int64_t>* sizes) {
  std::vector<int> lab(g.cells.size(), -1);
  sizes->clear();
  for (int64_t seed = 0; seed < g.numCells(); ++seed) {
    if (g.cells[size_t(seed)] || lab[size_t(seed)] >= 0) continue;
    const int id = int(sizes->size());
    std::vector<int64_t> stack = {seed};
    lab[size_t(seed)] = id;
    int64_t n = 0;
    while (!stack.empty()) {
      const Eigen::Vector3i c = g.cellOf(stack.back());
      stack.pop_back();
      ++n;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
            if (g.blocked(q) || lab[size_t(g.index(q))] >= 0) continue;
            lab[size_t(g.index(q))] = id;
            stack.push_back(g.index(q));
          }
    }
    sizes->push_back(n);
  }
  return lab;
}

}  // namespace

TEST(FreeComponents, MatchFloodFillOnRandomGrids) {
  std::mt19937 rng(31);
  int multi = 0;
  for (int trial = 0; trial < 60; ++trial) {
    VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {0.1 * (3 + trial % 9), 0.1 * (2 + trial % 7), 0.1 * (1 + trial % 5)}, 0.1);
    std::bernoulli_distribution occ(0.2 + 0.6 * (trial % 10) / 10.0);
    for (auto& c : g.cells) c = occ(rng);
    std::vector<int64_t> want_sizes;
    const std::vector<int> want = floodLabels(g, &want_sizes);
    std::vector<int> got;
    EXPECT_EQ(labelFreeComponents(g, &got), want_sizes) << "trial " << trial;
    EXPECT_EQ(got, want) << "trial " << trial;
    const FreeComponents fc(g);
    EXPECT_EQ(fc.sizes(), want_sizes);
    for (int64_t i = 0; i < g.numCells(); ++i) ASSERT_EQ(fc.label(g.cellOf(i)), want[size_t(i)]) << "trial " << trial;
    EXPECT_EQ(fc.label({-1, 0, 0}), -1);
    EXPECT_EQ(fc.label(g.size), -1);
    multi += want_sizes.size() > 1;
  }
  EXPECT_GT(multi, 10);  // the grids do split into several components
}

TEST(FreeComponents, DiagonalContactConnectsAndAWallSplits) {
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {0.99, 0.99, 0.99}, 0.1);
  for (int64_t i = 0; i < g.numCells(); ++i) {
    const Eigen::Vector3i c = g.cellOf(i);
    g.cells[size_t(i)] = c.x() == 5;  // a full wall at x = 5
  }
  FreeComponents a(g);
  ASSERT_EQ(a.sizes().size(), 2u);
  EXPECT_NE(a.label({4, 2, 2}), a.label({6, 2, 2}));
  EXPECT_EQ(a.label({5, 2, 2}), -1);
  g.cells[size_t(g.index({5, 9, 9}))] = 0;  // one free cell in the wall's corner: 26-connected
  FreeComponents b(g);
  ASSERT_EQ(b.sizes().size(), 1u);
  EXPECT_EQ(b.label({0, 0, 0}), b.label({9, 0, 0}));
  EXPECT_EQ(b.sizes()[0], g.numCells() - 99);
}
