#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <set>
#include <tuple>

#include "am_mapping/jps.h"

using namespace am_mapping;

namespace {

// Brute force: Dijkstra over every free cell of the same 26-connected grid.
double dijkstra(const VoxelGrid& g, const Eigen::Vector3i& s, const Eigen::Vector3i& t) {
  if (g.blocked(s) || g.blocked(t)) return -1.0;
  std::vector<double> dist(g.cells.size(), 1e18);
  using E = std::pair<double, int64_t>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> q;
  dist[size_t(g.index(s))] = 0.0;
  q.push({0.0, g.index(s)});
  while (!q.empty()) {
    auto [d, i] = q.top();
    q.pop();
    if (d > dist[size_t(i)]) continue;
    const Eigen::Vector3i c = g.cellOf(i);
    if (c == t) return d;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i m(dx, dy, dz);
          if (m.isZero() || g.blocked(c + m)) continue;
          const int64_t j = g.index(c + m);
          const double nd = d + std::sqrt(double(m.cwiseAbs().sum()));
          if (nd < dist[size_t(j)] - 1e-12) {
            dist[size_t(j)] = nd;
            q.push({nd, j});
          }
        }
  }
  return -1.0;
}

// The jump-point path is a chain of straight 26-connected runs through free cells;
// returns its length in cells, or -1 when a run is not straight or crosses a blocked cell.
double walk(const VoxelGrid& g, const std::vector<Eigen::Vector3i>& cells) {
  double len = 0.0;
  for (size_t i = 1; i < cells.size(); ++i) {
    const Eigen::Vector3i d = cells[i] - cells[i - 1];
    const int steps = d.cwiseAbs().maxCoeff();
    if (steps == 0) return -1.0;
    const Eigen::Vector3i u = d / steps;
    if (u * steps != d) return -1.0;
    for (int k = 1; k <= steps; ++k)
      if (g.blocked(cells[i - 1] + u * k)) return -1.0;
    len += steps * std::sqrt(double(u.cwiseAbs().sum()));
  }
  return len;
}

/// An n x (n + extra_y) x nz grid at 0.1 m with cells occupied at random (probability p) and,
/// with `wall`, a wall across x at the middle with holes where (y + z_factor z) % hole_every == 0.
VoxelGrid randomGrid(std::mt19937& rng, int n, int extra_y, int nz, double p, bool wall, int z_factor, int hole_every) {
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {0.1 * n - 0.01, 0.1 * (n + extra_y) - 0.01, 0.1 * nz - 0.01}, 0.1);
  std::bernoulli_distribution occ(p);
  for (auto& c : g.cells) c = occ(rng);
  if (wall) {
    const int x = g.size.x() / 2;
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y) g.cells[size_t(g.index({x, y, z}))] = (y + z_factor * z) % hole_every != 0;
  }
  return g;
}

}  // namespace

TEST(Jps, NaturalNeighboursAreTheSubMoves) {
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i d(dx, dy, dz);
        if (d.isZero()) continue;
        std::set<std::tuple<int, int, int>> expect, got;
        for (int mask = 1; mask < 8; ++mask) {
          const Eigen::Vector3i m(mask & 1 ? dx : 0, mask & 2 ? dy : 0, mask & 4 ? dz : 0);
          if (!m.isZero()) expect.insert({m.x(), m.y(), m.z()});
        }
        for (const auto& m : jpsNaturalDirections(d)) got.insert({m.x(), m.y(), m.z()});
        EXPECT_EQ(got, expect) << d.transpose();
      }
}

TEST(Jps, EmptyGridStraightAndDiagonal) {
  const VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {2.0, 2.0, 2.0}, 0.1);
  const auto r = jpsSearch(g, {0, 0, 0}, {19, 19, 19});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.cost, 19 * std::sqrt(3.0), 1e-9);
  EXPECT_EQ(r.cells.size(), 2u);  // pruned: start and goal only
  const auto r2 = jpsSearch(g, {0, 0, 0}, {19, 5, 0});
  ASSERT_TRUE(r2.found);
  EXPECT_NEAR(r2.cost, 5 * std::sqrt(2.0) + 14, 1e-9);
}

// Frees two random cells of g, searches between them with JPS and expects Dijkstra's
// optimum (found or not, same cost, the returned cells walk that cost from s to t). True when found.
bool expectOptimalBetweenRandomCells(VoxelGrid& g, std::mt19937& rng, int trial) {
  std::uniform_int_distribution<int> ux(0, g.size.x() - 1), uy(0, g.size.y() - 1), uz(0, g.size.z() - 1);
  const Eigen::Vector3i s(ux(rng), uy(rng), uz(rng)), t(ux(rng), uy(rng), uz(rng));
  g.cells[size_t(g.index(s))] = 0;
  g.cells[size_t(g.index(t))] = 0;
  const double best = dijkstra(g, s, t);
  const auto r = jpsSearch(g, s, t);
  EXPECT_EQ(r.found, best >= 0.0) << "trial " << trial;
  if (!r.found || best < 0.0) return false;
  EXPECT_NEAR(r.cost, best, 1e-6) << "trial " << trial;
  EXPECT_NEAR(walk(g, r.cells), r.cost, 1e-6) << "trial " << trial;
  EXPECT_EQ(r.cells.front(), s);
  EXPECT_EQ(r.cells.back(), t);
  return true;
}

TEST(Jps, OptimalAgainstDijkstraOnRandomGrids) {
  std::mt19937 rng(1234);
  int found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Some walls with holes, the case where forced neighbours matter.
    VoxelGrid g = randomGrid(rng, 6 + trial % 10, 2, 3 + trial % 6, 0.1 + 0.3 * ((trial * 7) % 10) / 10.0,
                             trial % 3 == 0, 1, 5);
    if (expectOptimalBetweenRandomCells(g, rng, trial)) ++found;
  }
  EXPECT_GT(found, 150);
}

TEST(Jps, BlockedEndsAndEnclosedGoal) {
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {1.0, 1.0, 1.0}, 0.1);
  for (int z = 3; z <= 7; ++z)
    for (int y = 3; y <= 7; ++y)
      for (int x = 3; x <= 7; ++x) g.cells[size_t(g.index({x, y, z}))] = 1;
  g.cells[size_t(g.index({5, 5, 5}))] = 0;  // a hollow inside a closed shell
  EXPECT_FALSE(jpsSearch(g, {0, 0, 0}, {5, 5, 5}).found);
  EXPECT_FALSE(jpsSearch(g, {0, 0, 0}, {4, 4, 4}).found);   // goal blocked
  EXPECT_FALSE(jpsSearch(g, {0, 0, 0}, {20, 0, 0}).found);  // goal outside the grid
  EXPECT_TRUE(jpsSearch(g, {0, 0, 0}, {9, 9, 9}).found);
}

TEST(Jps, TimeLimitStopsAnExhaustiveSearch) {
  // A cluttered grid whose goal is sealed in: proving "unreachable" needs many jump points.
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {4.0, 4.0, 2.0}, 0.1);
  std::mt19937 rng(9);
  std::bernoulli_distribution occ(0.2);
  for (auto& c : g.cells) c = occ(rng);
  const Eigen::Vector3i goal(30, 30, 10);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) g.cells[size_t(g.index(goal + Eigen::Vector3i(dx, dy, dz)))] = 1;
  g.cells[size_t(g.index(goal))] = 0;
  g.cells[0] = 0;
  const auto full = jpsSearch(g, {0, 0, 0}, goal);
  EXPECT_FALSE(full.found);
  EXPECT_FALSE(full.timed_out);
  ASSERT_GT(full.expansions, 1000u);
  const auto limited = jpsSearch(g, {0, 0, 0}, goal, 1e-9);
  EXPECT_FALSE(limited.found);
  EXPECT_TRUE(limited.timed_out);
  EXPECT_LT(limited.expansions, full.expansions);
}

TEST(Jps, OptimalOnLargerGridsAwayFromTheBorder) {
  // Larger grids, so most jumps run through cells away from the border (the fast path).
  std::mt19937 rng(77);
  for (int trial = 0; trial < 20; ++trial) {
    VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {2.99, 2.49, 1.99}, 0.1);
    std::bernoulli_distribution occ(0.05 + 0.02 * trial);
    for (auto& c : g.cells) c = occ(rng);
    expectOptimalBetweenRandomCells(g, rng, trial);
  }
}

TEST(Jps, PreparedGridGivesThePlainGridsResult) {
  // JpsGrid pads the grid with a blocked border: paths along the border, through it, and
  // from cells outside must be what the plain grid (out-of-grid = blocked) gives.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {0.1 * (4 + trial % 7), 0.1 * (3 + trial % 5), 0.1 * (2 + trial % 4)}, 0.1);
    std::bernoulli_distribution occ(0.1 + 0.02 * trial);
    for (auto& c : g.cells) c = occ(rng);
    const JpsGrid jg(g);
    EXPECT_EQ(jg.size(), g.size);
    std::uniform_int_distribution<int> ux(-1, g.size.x()), uy(-1, g.size.y()), uz(-1, g.size.z());
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector3i s(ux(rng), uy(rng), uz(rng)), t(ux(rng), uy(rng), uz(rng));
      EXPECT_EQ(jg.blocked(s), g.blocked(s));
      const auto a = jpsSearch(jg, s, t), b = jpsSearch(g, s, t);
      ASSERT_EQ(a.found, b.found) << "trial " << trial;
      EXPECT_EQ(a.cells, b.cells);
      EXPECT_EQ(a.cost, b.cost);
      EXPECT_EQ(a.expansions, b.expansions);
      const double best = dijkstra(g, s, t);
      EXPECT_EQ(a.found, best >= 0.0);
      if (a.found) {
        EXPECT_NEAR(a.cost, best, 1e-6);
      }
      if (g.inside(s)) {
        EXPECT_EQ(jg.cellOf(jg.index(s)), s);
      }
    }
  }
}

TEST(Jps, CoarseGridIsFreeWhereAnyFineCellIs) {
  std::mt19937 rng(8);
  VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {1.09, 0.79, 0.59}, 0.1);  // 11 x 8 x 6: partial blocks
  std::bernoulli_distribution occ(0.9);
  for (auto& c : g.cells) c = occ(rng);
  for (int f : {2, 3, 4}) {
    const VoxelGrid c = coarsenFree(g, f);
    ASSERT_EQ(c.size, ((g.size.array() + f - 1) / f).matrix());
    for (int64_t i = 0; i < c.numCells(); ++i) {
      const Eigen::Vector3i b = c.cellOf(i);
      bool any_free = false;
      for (int64_t k = 0; k < g.numCells(); ++k)
        if (g.cellOf(k).x() / f == b.x() && g.cellOf(k).y() / f == b.y() && g.cellOf(k).z() / f == b.z())
          any_free = any_free || !g.cells[size_t(k)];
      EXPECT_EQ(c.cells[size_t(i)] == 0, any_free) << "factor " << f << " block " << b.transpose();
    }
  }
}

TEST(Jps, GuidedSearchFindsNearShortestValidPaths) {
  // Rooms behind walls with holes (detours the coarse distances know about) and clutter.
  std::mt19937 rng(21);
  int found = 0;
  double worst = 1.0;
  for (int trial = 0; trial < 60; ++trial) {
    VoxelGrid g = VoxelGrid::covering({0, 0, 0}, {2.99, 1.99, 0.99}, 0.1);
    std::bernoulli_distribution occ(0.02 * (trial % 8));
    for (auto& c : g.cells) c = occ(rng);
    for (int x : {8, 16, 24})
      for (int z = 0; z < g.size.z(); ++z)
        for (int y = 0; y < g.size.y(); ++y) g.cells[size_t(g.index({x, y, z}))] = !(y == (x * 7 + trial) % 20 && z < 4);
    std::uniform_int_distribution<int> ux(0, g.size.x() - 1), uy(0, g.size.y() - 1), uz(0, g.size.z() - 1);
    const Eigen::Vector3i s(ux(rng), uy(rng), uz(rng)), t(ux(rng), uy(rng), uz(rng));
    g.cells[size_t(g.index(s))] = 0;
    g.cells[size_t(g.index(t))] = 0;
    const JpsGrid fine(g);
    const int f = 2 + trial % 3;
    const JpsGrid coarse(coarsenFree(g, f));
    const double best = dijkstra(g, s, t);
    const auto r = jpsSearchGuided(fine, coarse, f, s, t);
    ASSERT_EQ(r.found, best >= 0.0) << "trial " << trial;
    EXPECT_FALSE(r.timed_out);
    if (!r.found) continue;
    ++found;
    EXPECT_EQ(r.cells.front(), s);
    EXPECT_EQ(r.cells.back(), t);
    EXPECT_NEAR(walk(g, r.cells), r.cost, 1e-6) << "trial " << trial;  // a valid free path
    EXPECT_GE(r.cost, best - 1e-6);
    EXPECT_LE(r.cost, 1.05 * best + 1e-6) << "trial " << trial;
    worst = std::max(worst, r.cost / std::max(best, 1e-9));
    // Factor 1 is the exact search.
    EXPECT_EQ(jpsSearchGuided(fine, fine, 1, s, t).cost, jpsSearch(fine, s, t).cost);
  }
  EXPECT_GT(found, 20);
  RecordProperty("worst_cost_ratio", std::to_string(worst));
}

TEST(Jps, StraightJumpTablesGiveTheScanningSearchsResult) {
  // The tables (built for large grids) replace the scan of every straight jump: forced on small
  // random grids with walls, the search must return exactly what scanning returns (path,
  // cost, expansions), and that is optimal (Dijkstra).
  std::mt19937 rng(99);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const VoxelGrid g = randomGrid(rng, 8 + trial % 12, 3, 3 + trial % 7, 0.05 + 0.3 * ((trial * 7) % 10) / 10.0,
                                   trial % 2 == 0, 2, 6);
    const JpsGrid tables(g, 0), scanning(g, std::numeric_limits<int64_t>::max());
    ASSERT_NE(tables.straightJumps(0), nullptr);
    ASSERT_EQ(scanning.straightJumps(0), nullptr);
    std::uniform_int_distribution<int> ux(0, g.size.x() - 1), uy(0, g.size.y() - 1), uz(0, g.size.z() - 1);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3i s(ux(rng), uy(rng), uz(rng)), t(ux(rng), uy(rng), uz(rng));
      const GridSearchResult a = jpsSearch(tables, s, t), b = jpsSearch(scanning, s, t);
      EXPECT_EQ(a.found, b.found) << trial;
      EXPECT_EQ(a.cells, b.cells) << trial;
      EXPECT_EQ(a.cost, b.cost) << trial;
      EXPECT_EQ(a.expansions, b.expansions) << trial;
      if (a.found) {
        EXPECT_NEAR(a.cost, dijkstra(g, s, t), 1e-6) << trial;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200);
}
