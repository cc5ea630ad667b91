// OccupancyMap::insertCloud's machinery (issue 18): the ray traversal, the Morton codes, the batch
// tree update and the clamp shadow, each against OctoMap's own implementation, node by node.
// No timing here: the benchmark (am_bench_sensor) measures.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "am_mapping/cloud_insert.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/ray_batch.h"

using namespace am_mapping;

namespace {

/// "" when both trees have the same nodes (keys, depths, leaf or not) with the same log-odds,
/// else the first difference.
std::string treeDifference(const octomap::OcTree& a, const octomap::OcTree& b) {
  if (a.size() != b.size()) return "sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  auto i = a.begin_tree(), j = b.begin_tree();
  for (; i != a.end_tree() && j != b.end_tree(); ++i, ++j) {
    if (i.getKey() != j.getKey() || i.getDepth() != j.getDepth() || i.isLeaf() != j.isLeaf() ||
        i->getLogOdds() != j->getLogOdds()) {
      std::ostringstream why;
      why << "node at " << i.getCoordinate() << " depth " << i.getDepth() << " (leaf " << i.isLeaf() << ", "
          << i->getLogOdds() << ") vs " << j.getCoordinate() << " depth " << j.getDepth() << " (leaf " << j.isLeaf()
          << ", " << j->getLogOdds() << ")";
      return why.str();
    }
  }
  return (i == a.end_tree()) == (j == b.end_tree()) ? "" : "different node counts";
}

/// "" when every voxel of `a` has the log-odds it has in `b` and the other way round (the
/// structure may differ), and every inner node of `a` holds its children's maximum.
std::string voxelDifference(const octomap::OcTree& a, const octomap::OcTree& b) {
  for (int pass = 0; pass < 2; ++pass) {
    const octomap::OcTree& x = pass == 0 ? a : b;
    const octomap::OcTree& y = pass == 0 ? b : a;
    for (auto it = x.begin_leafs(), end = x.end_leafs(); it != end; ++it) {
      const octomap::OcTreeNode* other = y.search(it.getKey());
      if (other == nullptr || other->getLogOdds() != it->getLogOdds())
        return "voxel at " + std::to_string(it.getX()) + ", " + std::to_string(it.getY()) + ", " +
               std::to_string(it.getZ());
    }
  }
  for (auto it = a.begin_tree(), end = a.end_tree(); it != end; ++it)
    if (!it.isLeaf() && it->getLogOdds() != it->getMaxChildLogOdds()) return "an inner node is not its children's max";
  return "";
}

/// A cloud of `n` points, one per 0.1 m cell (so the voxel-grid filter keeps them as they are),
/// around `origin` at 0.3 .. `far` m, denser towards a few directions (rays overlap, voxels get
/// hit again and again); none within 1 mm of `range` (the two implementations measure ranges in
/// float and double).
std::vector<Eigen::Vector3d> makeCloud(std::mt19937* rng, const Eigen::Vector3d& origin, int n, double far,
                                       double range) {
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lobes[] = {{1, 0, 0}, {0, 1, 0.2}, {-0.7, -0.7, -0.1}};
  std::vector<Eigen::Vector3d> pts;
  std::set<std::tuple<long, long, long>> used;
  while (int(pts.size()) < n) {
    Eigen::Vector3d d(n01(*rng), n01(*rng), n01(*rng));
    if (u(*rng) < 0.6) d = lobes[pts.size() % 3] + 0.15 * d;
    const double r = u(*rng) < 0.5 ? 2.5 + 0.05 * n01(*rng) : 0.3 + (far - 0.3) * u(*rng);
    const Eigen::Vector3d p = origin + d.normalized() * r;
    if (std::abs((p - origin).norm() - range) < 1e-3) continue;
    const auto cell = std::make_tuple(std::lround(std::floor(p.x() / 0.1)), std::lround(std::floor(p.y() / 0.1)),
                                      std::lround(std::floor(p.z() / 0.1)));
    if (used.insert(cell).second) pts.push_back(p);
  }
  return pts;
}

void referenceInsert(octomap::OcTree* ref, const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& origin,
                     double range) {
  octomap::Pointcloud pc;
  for (const auto& p : pts) pc.push_back(float(p.x()), float(p.y()), float(p.z()));
  ref->insertPointCloud(pc, octomap::point3d(float(origin.x()), float(origin.y()), float(origin.z())),
                        range > 0.0 ? range : -1.0, false, false);
}

}  // namespace

TEST(CloudInsert, RayKeysAreOctomapsOwn) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n01;
  size_t keys = 0;
  for (double res : {0.1, 0.05, 0.08}) {
    octomap::OcTree tree(res);
    octomap::KeyRay ray;
    for (int i = 0; i < 20000; ++i) {
      // Origins anywhere, also on voxel faces; directions random, along axes, along diagonals.
      octomap::point3d o(float(5 * u(rng)), float(5 * u(rng)), float(2 * u(rng)));
      if (i % 7 == 0)
        o = octomap::point3d(float(res * std::round(o.x() / res)), o.y(), float(res * std::round(o.z() / res)));
      octomap::point3d d(float(n01(rng)), float(n01(rng)), float(n01(rng)));
      if (i % 11 == 0) d = octomap::point3d(float(i % 2 ? 1 : -1), 0.0f, 0.0f);
      if (i % 13 == 0) d = octomap::point3d(1.0f, 1.0f, float(i % 3) - 1.0f);
      if (i % 19 == 0) {  // from a voxel corner along a diagonal: ties between the axes
        o = octomap::point3d(float(res * std::round(o.x() / res)), float(res * std::round(o.y() / res)),
                             float(res * std::round(o.z() / res)));
        d = octomap::point3d(i % 2 ? 1.0f : -1.0f, i % 3 ? 1.0f : -1.0f, float(i % 5 % 3) - 1.0f);
      }
      const float len = i % 17 == 0 ? float(0.01 * std::abs(u(rng))) : float(20.0 * std::abs(u(rng)));
      const octomap::point3d e = o + d.normalized() * len;
      std::vector<octomap::OcTreeKey> ours;
      const bool ok = forEachRayKey(tree, o, e, [&](const octomap::OcTreeKey& k) { ours.push_back(k); });
      ASSERT_EQ(ok, tree.computeRayKeys(o, e, ray));
      ASSERT_EQ(ours, std::vector<octomap::OcTreeKey>(ray.begin(), ray.end())) << "res " << res << " ray " << i;
      keys += ours.size();
    }
    // Outside the tree's key range: refused, nothing visited.
    int visited = 0;
    EXPECT_FALSE(forEachRayKey(tree, octomap::point3d(0, 0, 0), octomap::point3d(1e5f, 0, 0),
                               [&](const octomap::OcTreeKey&) { ++visited; }));
    EXPECT_EQ(visited, 0);
  }
  EXPECT_GT(keys, 1000000u);
}

TEST(CloudInsert, LeafUpdateCodesFollowTheTreeOrder) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> near(32768 - 300, 32768 + 300), any(0, 65535);
  std::vector<uint64_t> codes, sorted;
  for (int i = 0; i < 50000; ++i) {
    std::uniform_int_distribution<int>& d = i % 5 ? near : any;
    const octomap::OcTreeKey k(octomap::key_type(d(rng)), octomap::key_type(d(rng)), octomap::key_type(d(rng)));
    const uint64_t code = leafUpdateCode(k, i % 3 == 0);
    ASSERT_EQ(keyOfLeafUpdate(code), k);
    ASSERT_EQ(code & 1u, i % 3 == 0 ? 1u : 0u);
    // The child index at each depth is the one OctoMap computes.
    for (unsigned depth = 0; depth < 16; ++depth)
      ASSERT_EQ((code >> (1 + 3 * (15 - depth))) & 7u, octomap::computeChildIdx(k, int(15 - depth)));
    codes.push_back(code);
  }
  sorted = codes;
  std::sort(sorted.begin(), sorted.end());
  std::vector<uint64_t> buffer;
  sortLeafUpdates(&codes, &buffer);
  EXPECT_EQ(codes, sorted);
}

TEST(CloudInsert, BatchUpdatesEqualUpdateNodeNodeByNode) {
  // Batches of clustered keys, hits and misses, into one growing tree: many voxels reach both
  // clamping thresholds, whole nodes are pruned and expanded again. The reference applies
  // OcTree::updateNode per key, in a shuffled order.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> offset(-40, 40);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  octomap::OcTree ours(0.1), ref(0.1);
  std::vector<uint64_t> codes, buffer;
  std::vector<float> values;
  for (int batch = 0; batch < 60; ++batch) {
    std::set<uint64_t> keys;  // unique keys per batch, as insertCloud makes them
    codes.clear();
    const int cx = 32768 + offset(rng) / 4, cy = 32768 + offset(rng) / 4;
    while (keys.size() < 6000) {
      const octomap::OcTreeKey k(octomap::key_type(cx + offset(rng) / 3), octomap::key_type(cy + offset(rng) / 3),
                                 octomap::key_type(32768 + offset(rng) / 8));
      if (!keys.insert(uint64_t(k[0]) | uint64_t(k[1]) << 16 | uint64_t(k[2]) << 32).second) continue;
      // Mostly misses, hits in a slab: free space clamps at the minimum, the slab at the maximum.
      codes.push_back(leafUpdateCode(k, std::abs(int(k[2]) - 32770) < 1 ? u(rng) < 0.9 : u(rng) < 0.05));
    }
    std::vector<uint64_t> shuffled = codes;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (const uint64_t c : shuffled) ref.updateNode(keyOfLeafUpdate(c), bool(c & 1u), false);
    sortLeafUpdates(&codes, &buffer);
    applyLeafUpdates(&ours, codes, &values);
    ASSERT_EQ(treeDifference(ours, ref), "") << "batch " << batch;
    for (size_t i = 0; i < codes.size(); ++i)
      ASSERT_EQ(values[i], ref.search(keyOfLeafUpdate(codes[i]))->getLogOdds());
  }
  size_t at_min = 0, at_max = 0, pruned = 0;
  for (auto it = ours.begin_leafs(), end = ours.end_leafs(); it != end; ++it) {
    at_min += it->getLogOdds() == ours.getClampingThresMinLog();
    at_max += it->getLogOdds() == ours.getClampingThresMaxLog();
    pruned += it.getDepth() < 16;
  }
  EXPECT_GT(at_min, 100u);
  EXPECT_GT(at_max, 100u);
  EXPECT_GT(pruned, 100u);
}

TEST(CloudInsert, PruningCascadesAsUpdateNodesDoes) {
  // A 4 x 4 x 4 block (one depth-14 node) hit until 63 voxels are at the maximum and one just
  // below, then that one alone: its depth-15 node becomes prunable with an unchanged value
  // (the maximum), and then so does the depth-14 node above it. Likewise for misses.
  for (const bool hit : {true, false}) {
    octomap::OcTree ours(0.1), ref(0.1);
    std::vector<uint64_t> codes, buffer;
    std::vector<float> values;
    auto update = [&](int which) {  // 0: all, 1: all but (0, 0, 0), 2: (0, 0, 0) alone
      codes.clear();
      for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y)
          for (int z = 0; z < 4; ++z) {
            const bool corner = x + y + z == 0;
            if ((which == 1 && corner) || (which == 2 && !corner)) continue;
            const octomap::OcTreeKey k(octomap::key_type(32768 + x), octomap::key_type(32772 + y),
                                       octomap::key_type(32776 + z));
            codes.push_back(leafUpdateCode(k, hit));
            ref.updateNode(k, hit, false);
          }
      sortLeafUpdates(&codes, &buffer);
      applyLeafUpdates(&ours, codes, &values);
    };
    for (int r = 0; r < 4; ++r) update(0);  // one short of the threshold (4 x 0.85 < 3.5, 4 x -0.41 > -2)
    update(1);  // all but (0, 0, 0) reach it ...
    update(2);  // ... then (0, 0, 0) alone
    EXPECT_EQ(treeDifference(ours, ref), "") << (hit ? "hits" : "misses");
    const octomap::OcTreeNode* block = ours.search(octomap::OcTreeKey(32768, 32772, 32776), 14);
    ASSERT_NE(block, nullptr);
    EXPECT_FALSE(ours.nodeHasChildren(block));  // pruned at depth 14
  }
}

TEST(CloudInsert, BatchUpdatesOnALazilyWrittenTreeKeepItsVoxels) {
  // Nodes set lazily and completed by updateInnerOccupancy (as addBox writes them) are left
  // unpruned where updateNode would prune them on its way; the voxels still agree.
  octomap::OcTree ours(0.1);
  for (int x = 0; x < 16; ++x)
    for (int y = 0; y < 16; ++y)
      for (int z = 0; z < 4; ++z)
        ours.setNodeValue(octomap::OcTreeKey(octomap::key_type(32760 + x), octomap::key_type(32760 + y),
                                             octomap::key_type(32768 + z)),
                          ours.getClampingThresMaxLog(), true);
  ours.updateInnerOccupancy();
  octomap::OcTree ref(ours);
  std::vector<uint64_t> codes, buffer;
  std::vector<float> values;
  for (int round = 0; round < 8; ++round) {
    codes.clear();
    for (int x = 0; x < 24; ++x)
      for (int y = 0; y < 24; y += 1 + round % 2) {
        const octomap::OcTreeKey k(octomap::key_type(32756 + x), octomap::key_type(32756 + y),
                                   octomap::key_type(32769));
        codes.push_back(leafUpdateCode(k, (x + y + round) % 3 == 0));
        ref.updateNode(k, (x + y + round) % 3 == 0, false);
      }
    sortLeafUpdates(&codes, &buffer);
    applyLeafUpdates(&ours, codes, &values);
    ASSERT_EQ(voxelDifference(ours, ref), "") << "round " << round;
  }
}

TEST(CloudInsert, InsertCloudEqualsInsertPointCloudOverManyClouds) {
  // 40 clouds from four origins into one map whose bounds hold only part of each cloud, points
  // beyond the range (they clear free space up to it only), rays overlapping so that voxels
  // clamp both ways and nodes are pruned: the tree equals OcTree::insertPointCloud's node by
  // node after every cloud; then without a range limit, with a far return (the marks outside
  // the dense volume), and with NaN points (skipped).
  std::mt19937 rng(11);
  OccupancyMap map({-1.5, -1.0, -0.5}, {1.5, 1.0, 1.0}, 0.1);
  octomap::OcTree ref(0.1);
  CloudInsertConfig cfg;
  cfg.max_range = 3.0;
  const Eigen::Vector3d origins[] = {{0.05, -0.02, 0.01}, {0.63, 0.31, -0.2}, {-0.41, 0.12, 0.3}, {0.0, 0.0, 0.0}};
  for (int c = 0; c < 40; ++c) {
    const Eigen::Vector3d& o = origins[c % 4];
    const auto pts = makeCloud(&rng, o, 1500, 4.5, cfg.max_range);
    map.insertCloud(pts, o, cfg);
    referenceInsert(&ref, pts, o, cfg.max_range);
    ASSERT_EQ(treeDifference(map.tree(), ref), "") << "cloud " << c;
  }
  size_t pruned = 0, at_max = 0;
  for (auto it = ref.begin_leafs(), end = ref.end_leafs(); it != end; ++it) {
    pruned += it.getDepth() < 16;
    at_max += it->getLogOdds() == ref.getClampingThresMaxLog();
  }
  EXPECT_GT(pruned, 50u);
  EXPECT_GT(at_max, 50u);

  cfg.max_range = 0.0;  // no limit: every return is a hit
  auto pts = makeCloud(&rng, origins[0], 800, 4.0, -1.0);
  pts.emplace_back(origins[0] + Eigen::Vector3d(250.0, 3.0, -1.0));  // 25 m of voxels beyond the volume's reach
  referenceInsert(&ref, pts, origins[0], 0.0);
  pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  pts.emplace_back(1.0, std::numeric_limits<double>::infinity(), 0.0);
  map.insertCloud(pts, origins[0], cfg);
  EXPECT_EQ(treeDifference(map.tree(), ref), "");
}

TEST(CloudInsert, FineResolutionAndLongRangeEqualInsertPointCloud) {
  // 0.05 m voxels and an 8 m range: a marking volume of 300^3 voxels (the larger dense case).
  std::mt19937 rng(17);
  OccupancyMap map({-2, -2, -1}, {2, 2, 1}, 0.05);
  octomap::OcTree ref(0.05);
  CloudInsertConfig cfg;
  cfg.max_range = 8.0;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d o(0.3 * c, -0.1 * c, 0.02);
    const auto pts = makeCloud(&rng, o, 1000, 9.0, cfg.max_range);
    map.insertCloud(pts, o, cfg);
    referenceInsert(&ref, pts, o, cfg.max_range);
    ASSERT_EQ(treeDifference(map.tree(), ref), "") << "cloud " << c;
  }
}

TEST(CloudInsert, OtherWritersInvalidateTheClampShadow) {
  // The shadow records which voxels sit at a clamping threshold. A writer other than
  // insertCloud changes voxels behind its back: the next cloud must not trust it (a miss
  // dropped on a box voxel "known" to be clamped free would leave the box at the maximum).
  std::mt19937 rng(13);
  OccupancyMap map({-3, -3, -1}, {3, 3, 2}, 0.1);
  CloudInsertConfig cfg;
  cfg.max_range = 4.0;
  const Eigen::Vector3d o(0.02, 0.03, 0.04);
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (int c = 0; c < 6; ++c) clouds.push_back(makeCloud(&rng, o, 1500, 3.5, cfg.max_range));
  for (int round = 0; round < 3; ++round)
    for (const auto& pts : clouds) map.insertCloud(pts, o, cfg);  // free space near o clamps
  size_t clamped_in_box = 0;  // the box below is drawn where free space has clamped
  for (double x = 0.45; x < 1.0; x += 0.1)
    for (double y = -0.35; y < 0.4; y += 0.1)
      for (double z = -0.25; z < 0.4; z += 0.1) {
        const octomap::OcTreeNode* n = map.tree().search(x, y, z);
        clamped_in_box += n != nullptr && n->getLogOdds() == map.tree().getClampingThresMinLog();
      }
  ASSERT_GT(clamped_in_box, 10u);

  auto check = [&](OccupancyMap* m, const std::string& what) {
    octomap::OcTree ref(m->tree());
    for (const auto& pts : clouds) {
      m->insertCloud(pts, o, cfg);
      referenceInsert(&ref, pts, o, cfg.max_range);
    }
    EXPECT_EQ(treeDifference(m->tree(), ref), "") << what;
  };
  BoxObstacle box;
  box.min = {0.4, -0.4, -0.3};
  box.max = {1.0, 0.4, 0.4};
  map.addBox(box);  // voxels clamped free become occupied
  check(&map, "after addBox");
  {
    OccupancyMap copy(map);  // a copy starts without the shadow, its source keeps its own
    copy.addBox(box);
    check(&copy, "a copy after addBox");
    check(&map, "its source");
  }
  EXPECT_GT(map.markUnknownOccupied(map.tree()), 0u);
  check(&map, "after markUnknownOccupied");
  map.clear();
  check(&map, "after clear");
}

TEST(CloudInsert, ClampShadowStartsAfreshWhenFull) {
  ClampShadow shadow;
  shadow.reset(-2.0f, 3.5f);
  EXPECT_EQ(shadow.stateOf(-2.0f), ClampShadow::kAtMin);
  EXPECT_EQ(shadow.stateOf(3.5f), ClampShadow::kAtMax);
  EXPECT_EQ(shadow.stateOf(-1.9f), ClampShadow::kOther);
  setTileCell(shadow.tileForWrite(7), 3, ClampShadow::kAtMin);
  setTileCell(shadow.tileForWrite(7), 4, ClampShadow::kAtMax);
  ASSERT_NE(shadow.tile(7), nullptr);
  EXPECT_EQ(tileCell(shadow.tile(7), 3), ClampShadow::kAtMin);
  EXPECT_EQ(tileCell(shadow.tile(7), 4), ClampShadow::kAtMax);
  EXPECT_EQ(tileCell(shadow.tile(7), 5), ClampShadow::kOther);
  EXPECT_EQ(shadow.tile(8), nullptr);
  shadow.markSynced(42, 100);
  EXPECT_TRUE(shadow.validFor(42, 100));
  EXPECT_FALSE(shadow.validFor(43, 100));
  EXPECT_FALSE(shadow.validFor(42, 101));
  for (uint64_t t = 100; shadow.numTiles() < ClampShadow::kMaxTiles; ++t) shadow.tileForWrite(t);
  shadow.tileForWrite(1);  // one more: everything is forgotten, which claims nothing false
  EXPECT_EQ(shadow.numTiles(), 1u);
  EXPECT_EQ(shadow.tile(7), nullptr);
  EXPECT_EQ(tileCell(shadow.tile(1), 0), ClampShadow::kOther);
}
