#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/shared_map.h"

using namespace am_mapping;

namespace {

MapSpec s1Spec() {
  MapSpec s;
  s.boxes.push_back({{0.0, -1.2, -0.6}, {0.6, 1.2, 1.2}, 0.0});
  return s;
}

// Robot hull at a level body pose (rotor tips, shoulder, elbow, end-effector).
std::vector<Eigen::Vector3d> hullAt(const Eigen::Vector3d& x) {
  return {x + Eigen::Vector3d(0.345, 0, 0), x + Eigen::Vector3d(-0.345, 0, 0), x + Eigen::Vector3d(0, 0.345, 0),
          x + Eigen::Vector3d(0, -0.345, 0), x + Eigen::Vector3d(0, 0, -0.09), x + Eigen::Vector3d(0.19, 0, -0.22),
          x + Eigen::Vector3d(0.4478, 0, -0.1401)};
}

// Every property the planner relies on; returns the first one violated, empty if none.
std::string checkCorridor(const OccupancyMap& map, const CorridorRequest& req, const CorridorResult& r) {
  if (r.polyhedra.empty()) return "no polyhedra";
  if (r.path.size() < 2) return "path too short";
  if ((r.path.front() - req.start).norm() > 1e-9 || (r.path.back() - req.goal).norm() > 1e-9)
    return "path does not join start and goal";
  const double h = 0.5 * map.resolution();
  const auto occupied = map.occupiedVoxelCentres();
  for (size_t i = 0; i < r.polyhedra.size(); ++i) {
    const Polyhedron& p = r.polyhedra[i];
    for (int f = 0; f < p.numFaces(); ++f)
      if (std::abs(p.A.row(f).norm() - 1.0) > 1e-9) return "normal not unit";
    if (!p.contains(p.seed)) return "seed outside";
    // Exact geometry (the map's boxes are all of it): no point of a 5 x 5 x 5 lattice over each
    // box, its corners and faces included, lies strictly inside a polyhedron.
    for (const BoxObstacle& box : map.exactGeometry() ? map.boxes() : std::vector<BoxObstacle>{}) {
      const std::vector<Eigen::Vector3d> corners = box.corners();
      for (int k = 0; k < 125; ++k) {
        const double u = (k % 5) / 4.0, v = (k / 5 % 5) / 4.0, w = (k / 25) / 4.0;
        const Eigen::Vector3d x0 = corners[0] + u * (corners[1] - corners[0]), x1 = corners[2] + u * (corners[3] - corners[2]);
        const Eigen::Vector3d y0 = x0 + v * (x1 - x0);
        const Eigen::Vector3d x2 = corners[4] + u * (corners[5] - corners[4]), x3 = corners[6] + u * (corners[7] - corners[6]);
        const Eigen::Vector3d y1 = x2 + v * (x3 - x2);
        if (p.maxViolation(y0 + w * (y1 - y0)) < -1e-9) return "polyhedron " + std::to_string(i) + " reaches into a box";
      }
    }
    // No occupied voxel: its centre and 8 points near its corners are all outside (the voxels
    // of exact geometry are only its conservative picture).
    for (const auto& c : map.exactGeometry() ? std::vector<Eigen::Vector3d>{} : occupied) {
      if (p.maxViolation(c) > 0.5 * std::sqrt(3.0) * map.resolution() + 1e-9) continue;  // far: cheap skip
      for (int k = 0; k < 9; ++k) {
        Eigen::Vector3d q = c;
        if (k < 8)
          for (int a = 0; a < 3; ++a) q(a) += ((k >> a) & 1 ? 0.98 : -0.98) * h;
        if (p.maxViolation(q) < -1e-9) return "polyhedron " + std::to_string(i) + " contains an occupied voxel";
      }
    }
  }
  // Bounds: the corners of each polyhedron's box are what limit it; sample the outside.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d c = 0.5 * (map.boundsMin() + map.boundsMax()), e = map.boundsMax() - map.boundsMin();
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d q = c + Eigen::Vector3d(u(rng) * e.x(), u(rng) * e.y(), u(rng) * e.z());
    if (map.inBounds(q)) continue;
    for (const auto& p : r.polyhedra)
      if (p.contains(q)) return "polyhedron reaches outside the bounds";
  }
  for (size_t i = 1; i < r.polyhedra.size(); ++i) {
    // Overlap with an interior: some point on the path strictly inside both.
    bool overlap = false;
    for (size_t s = 0; s + 1 < r.path.size() && !overlap; ++s)
      for (int k = 0; k <= 50 && !overlap; ++k) {
        const Eigen::Vector3d q = r.path[s] + (r.path[s + 1] - r.path[s]) * (k / 50.0);
        overlap = r.polyhedra[i - 1].contains(q, 1e-4) && r.polyhedra[i].contains(q, 1e-4);
      }
    if (!overlap) return "polyhedra " + std::to_string(i - 1) + " and " + std::to_string(i) + " do not overlap";
  }
  if (r.junctions.size() + 1 != r.polyhedra.size()) return "junction count";
  for (size_t j = 0; j < r.junctions.size(); ++j)
    if (!r.polyhedra[j].contains(r.junctions[j], 1e-4) || !r.polyhedra[j + 1].contains(r.junctions[j], 1e-4))
      return "junction " + std::to_string(j) + " not inside both polyhedra";
  for (const auto& k : req.start_keep_points)
    if (!r.polyhedra.front().contains(k)) return "start keep point outside the first polyhedron";
  for (const auto& k : req.goal_keep_points)
    if (!r.polyhedra.back().contains(k)) return "goal keep point outside the last polyhedron";
  for (size_t s = 0; s + 1 < r.path.size(); ++s)
    for (int k = 0; k <= 50; ++k) {
      const Eigen::Vector3d q = r.path[s] + (r.path[s + 1] - r.path[s]) * (k / 50.0);
      bool in = false;
      for (const auto& p : r.polyhedra) in = in || p.contains(q);
      if (!in) return "path point outside every polyhedron";
    }
  return "";
}

}  // namespace

TEST(CorridorBuilder, S1CorridorHoldsTheRobot) {
  const auto map = OccupancyMap::fromSpec(s1Spec());
  CorridorRequest req;
  req.start = {-1.0, 0.0, 0.6};
  req.goal = {1.2, 0.0, 1.4};
  req.start_keep_points = hullAt(req.start);
  req.goal_keep_points = hullAt(req.goal);
  req.goal_keep_points.push_back({1.6, 0.0, 1.2});  // the end-effector goal
  const CorridorBuilder builder{CorridorConfig{}};
  const CorridorResult r = builder.build(*map, req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(checkCorridor(*map, req, r), "");
  EXPECT_LE(r.polyhedra.size(), 4u);
  // Path stays inflation_radius (minus the grid's discretisation) from the wall.
  for (size_t s = 0; s + 1 < r.path.size(); ++s)
    for (int k = 0; k <= 20; ++k)
      EXPECT_GT(map->distanceToObstacle(r.path[s] + (r.path[s + 1] - r.path[s]) * (k / 20.0)), 0.25);
}

TEST(CorridorBuilder, PathShapesAreHeldAlongTheSegmentsWhereTheyFit) {
  // An L-shaped hallway (walls 1.2 m apart): with a robot shape, every polyhedron that can
  // holds it placed anywhere along its segment, so the shape fits at every junction; a shape
  // wider than the hallway fits nowhere and the corridor is the one grown without it.
  MapSpec spec;
  spec.bounds_min = {-1.0, -1.0, 0.0};
  spec.bounds_max = {6.0, 6.0, 2.0};
  spec.resolution = 0.1;
  spec.boxes.push_back({{-1.0, -1.0, 0.0}, {6.0, 0.0, 2.0}, 0.0});  // outer wall along x
  spec.boxes.push_back({{1.2, 1.2, 0.0}, {6.0, 6.0, 2.0}, 0.0});    // inner block of the L
  spec.boxes.push_back({{-1.0, -1.0, 0.0}, {0.0, 6.0, 2.0}, 0.0});  // outer wall along y
  const auto map = OccupancyMap::fromSpec(spec);
  CorridorConfig cfg;
  cfg.inflation_radius = 0.3;
  const CorridorBuilder builder(cfg);
  CorridorRequest req;
  req.start = {5.0, 0.6, 1.0};
  req.goal = {0.6, 5.0, 1.0};
  const CorridorResult plain = builder.build(*map, req);
  ASSERT_TRUE(plain.ok()) << plain.reason;
  EXPECT_EQ(plain.polyhedra_holding_shape, 0);

  std::vector<Eigen::Vector3d> shape;  // a 0.3 m cube around the path point
  for (int k = 0; k < 8; ++k)
    shape.emplace_back((k & 1 ? 0.15 : -0.15), (k & 2 ? 0.15 : -0.15), (k & 4 ? 0.15 : -0.15));
  req.path_shapes = {shape};
  const CorridorResult held = builder.build(*map, req);
  ASSERT_TRUE(held.ok()) << held.reason;
  EXPECT_EQ(checkCorridor(*map, req, held), "");
  EXPECT_EQ(held.polyhedra_holding_shape, static_cast<int>(held.polyhedra.size()));
  for (size_t j = 0; j < held.junctions.size(); ++j)
    for (const auto& o : shape) {
      EXPECT_TRUE(held.polyhedra[j].contains(held.junctions[j] + o, -1e-9)) << "junction " << j;
      EXPECT_TRUE(held.polyhedra[j + 1].contains(held.junctions[j] + o, -1e-9)) << "junction " << j;
    }
  // Along each segment too (convexity): the shape at path points inside a polyhedron's reach.
  for (size_t s = 0; s + 1 < held.path.size(); ++s)
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector3d q = held.path[s] + (held.path[s + 1] - held.path[s]) * (k / 10.0);
      bool some = false;
      for (const auto& p : held.polyhedra) {
        bool all = true;
        for (const auto& o : shape) all = all && p.contains(q + o, -1e-9);
        some = some || all;
      }
      EXPECT_TRUE(some) << "path point " << q.transpose();
    }

  for (auto& o : shape) o *= 5.0;  // 1.5 m: wider than the hallway
  req.path_shapes = {shape};
  const CorridorResult none = builder.build(*map, req);
  ASSERT_TRUE(none.ok()) << none.reason;
  EXPECT_EQ(none.polyhedra_holding_shape, 0);
  EXPECT_EQ(none.polyhedra.size(), plain.polyhedra.size());
  EXPECT_EQ(checkCorridor(*map, req, none), "");
}

TEST(CorridorBuilder, OmplPlannersGiveValidCorridors) {
  const auto map = OccupancyMap::fromSpec(s1Spec());
  for (SearchMethod m : {SearchMethod::kOmplRrtConnect, SearchMethod::kOmplInformedRrtStar}) {
    CorridorConfig cfg;
    cfg.method = m;
    cfg.ompl_time_limit_s = 0.2;
    CorridorRequest req;
    req.start = {-1.0, 0.0, 0.6};
    req.goal = {1.2, 0.0, 1.4};
    const CorridorResult r = CorridorBuilder(cfg).build(*map, req);
    ASSERT_TRUE(r.ok()) << toString(m) << ": " << r.reason;
    EXPECT_EQ(checkCorridor(*map, req, r), "") << toString(m);
  }
  SearchMethod m;
  EXPECT_TRUE(searchMethodFromString("informed_rrt_star", &m));
  EXPECT_EQ(m, SearchMethod::kOmplInformedRrtStar);
  EXPECT_FALSE(searchMethodFromString("rrt*", &m));
}

TEST(CorridorBuilder, RandomBoxWorldsManySeeds) {
  int successes = 0;
  for (int seed = 0; seed < 120; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(-2.3, 2.3), uy(-3.3, 3.3), uz(-0.4, 2.8), us(0.2, 1.2), uyaw(-1.5, 1.5);
    MapSpec spec;
    spec.resolution = seed % 3 == 0 ? 0.08 : 0.1;
    const int nbox = 3 + seed % 6;
    for (int b = 0; b < nbox; ++b) {
      const Eigen::Vector3d c(ux(rng), uy(rng), uz(rng)), s(us(rng), us(rng), us(rng) * 2.0);
      spec.boxes.push_back({c - s / 2, c + s / 2, seed % 2 ? uyaw(rng) : 0.0});
    }
    const auto map = OccupancyMap::fromSpec(spec);
    auto freePoint = [&]() {
      for (int k = 0; k < 1000; ++k) {
        // Far enough inside the bounds for the whole hull.
        const Eigen::Vector3d p(0.8 * ux(rng), 0.85 * uy(rng), std::uniform_real_distribution<double>(0.2, 2.4)(rng));
        if (map->distanceToObstacle(p) > 0.7) return p;
      }
      return Eigen::Vector3d(0, 0, 0);
    };
    CorridorRequest req;
    req.start = freePoint();
    req.goal = freePoint();
    req.start_keep_points = hullAt(req.start);
    req.goal_keep_points = hullAt(req.goal);
    CorridorConfig cfg;
    cfg.local_box_half_size = 1.0 + 0.5 * (seed % 4);
    cfg.shrink_distance = seed % 5 == 0 ? 0.02 : 0.0;
    const CorridorResult r = CorridorBuilder(cfg).build(*map, req);
    if (r.status == CorridorStatus::kUnreachable) continue;  // a wall of boxes can cut the map
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.status) << ": " << r.reason;
    ++successes;
    EXPECT_EQ(checkCorridor(*map, req, r), "") << "seed " << seed;
  }
  EXPECT_GE(successes, 90);
}

TEST(CorridorBuilder, EachFailureStatus) {
  MapSpec spec = s1Spec();
  // A closed hollow shell around (-1.5, 2.5, 1.5): its inside is free but unreachable.
  spec.boxes.push_back({{-2.3, 1.7, 0.7}, {-0.7, 1.9, 2.3}, 0.0});
  spec.boxes.push_back({{-2.3, 3.1, 0.7}, {-0.7, 3.3, 2.3}, 0.0});
  spec.boxes.push_back({{-2.3, 1.7, 0.7}, {-2.1, 3.3, 2.3}, 0.0});
  spec.boxes.push_back({{-0.9, 1.7, 0.7}, {-0.7, 3.3, 2.3}, 0.0});
  spec.boxes.push_back({{-2.3, 1.7, 0.7}, {-0.7, 3.3, 0.9}, 0.0});
  spec.boxes.push_back({{-2.3, 1.7, 2.1}, {-0.7, 3.3, 2.3}, 0.0});
  const auto map = OccupancyMap::fromSpec(spec);
  CorridorConfig jps_config;
  jps_config.jps_time_limit_s = 60.0;  // the outcome must not depend on the machine's load (JPS timed out under ASan at load 10)
  const CorridorBuilder jps{jps_config};
  auto status = [&](const CorridorBuilder& b, Eigen::Vector3d s, Eigen::Vector3d g,
                    std::vector<Eigen::Vector3d> goal_keep = {}) {
    CorridorRequest req;
    req.start = s;
    req.goal = g;
    req.goal_keep_points = goal_keep;
    const CorridorResult r = b.build(*map, req);
    EXPECT_FALSE(r.reason.empty());
    if (!r.ok()) {
      EXPECT_TRUE(r.polyhedra.empty());
    }
    return r.status;
  };
  const Eigen::Vector3d s(-1.0, 0.0, 0.6), g(1.2, 0.0, 1.4);
  EXPECT_EQ(status(jps, s, g), CorridorStatus::kSuccess);
  EXPECT_EQ(status(jps, {-3.0, 0, 0.6}, g), CorridorStatus::kStartOutOfBounds);
  EXPECT_EQ(status(jps, s, {1.2, 0, 3.5}), CorridorStatus::kGoalOutOfBounds);
  EXPECT_EQ(status(jps, {0.3, 0, 0.5}, g), CorridorStatus::kStartOccupied);
  EXPECT_EQ(status(jps, s, {0.3, 0.5, 1.0}), CorridorStatus::kGoalOccupied);
  EXPECT_EQ(status(jps, s, {-1.5, 2.5, 1.5}), CorridorStatus::kUnreachable);
  CorridorConfig ompl;
  ompl.method = SearchMethod::kOmplRrtConnect;
  ompl.ompl_time_limit_s = 0.05;
  // The sealed goal is unreachable for every method (the free components say so first); a
  // reachable goal behind the wall with a microsecond's budget times out.
  EXPECT_EQ(status(CorridorBuilder(ompl), s, {-1.5, 2.5, 1.5}), CorridorStatus::kUnreachable);
  ompl.ompl_time_limit_s = 1e-6;
  EXPECT_EQ(status(CorridorBuilder(ompl), s, g), CorridorStatus::kTimeout);
  // The end-effector goal inside the wall cannot be held by any obstacle-free polyhedron.
  EXPECT_EQ(status(jps, s, g, {Eigen::Vector3d(0.55, 0.0, 1.1)}), CorridorStatus::kDecompositionFailed);
  CorridorConfig bad;
  bad.inflation_radius = -1.0;
  EXPECT_THROW(CorridorBuilder{bad}, std::invalid_argument);
  CorridorConfig bad_factor;
  bad_factor.jps_coarse_factor = 0;
  EXPECT_THROW(CorridorBuilder{bad_factor}, std::invalid_argument);
}

TEST(CorridorBuilder, HoldsAroundAgreesWithTheDecomposition) {
  // S1's wall spans x 0 .. 0.6. A level hull in front of it (its end effector 0.448 m ahead of
  // the body) as goal keep points: 4.4 cm short of the wall it is held, with the end effector
  // 0.8 cm into the wall (and its first voxel) it is not, and build() says the same for that
  // goal: against the box itself (the map is exact) and against its voxels (the same voxels
  // in a map rebuilt from its octree, which is not exact).
  const auto exact = OccupancyMap::fromSpec(s1Spec());
  const auto voxels = OccupancyMap::fromOctreeBytes(exact->octreeBytes(), exact->boundsMin(), exact->boundsMax());
  ASSERT_TRUE(exact->exactGeometry());
  ASSERT_FALSE(voxels->exactGeometry());
  const Eigen::Vector3d start(-1.5, 0.0, 0.8);
  for (const OccupancyMap* map : {exact.get(), voxels.get()}) {
    const CorridorBuilder builder{CorridorConfig()};
    for (const double body_x : {-0.49, -0.44}) {
      const Eigen::Vector3d body(body_x, 0.0, 0.8);
      const std::string held = builder.holdsAround(*map, body, hullAt(body));
      CorridorRequest req;
      req.start = start;
      req.goal = body;
      req.goal_keep_points = hullAt(body);
      const CorridorResult r = builder.build(*map, req);
      if (body_x < -0.45) {
        EXPECT_EQ(held, "") << body_x;
        EXPECT_TRUE(r.ok()) << r.reason;
      } else {
        const char* what = map->exactGeometry() ? "cannot be separated from the obstacle box"
                                                : "cannot be separated from the occupied voxel";
        EXPECT_NE(held.find(what), std::string::npos) << held;
        EXPECT_EQ(r.status, CorridorStatus::kDecompositionFailed) << r.reason;
      }
    }
  }
  const auto map = OccupancyMap::fromSpec(s1Spec());
  const CorridorBuilder builder{CorridorConfig()};
  // Keep points beyond the map bounds are refused with the point.
  EXPECT_NE(builder.holdsAround(*map, start, {Eigen::Vector3d(-3.0, 0.0, 0.8)}).find("outside the map bounds"),
            std::string::npos);
}

TEST(CorridorBuilder, ShrinkKeepsEveryVoxelThatFarOutside) {
  const auto map = OccupancyMap::fromSpec(s1Spec());
  CorridorConfig cfg;
  cfg.shrink_distance = 0.05;
  CorridorRequest req;
  req.start = {-1.0, 0.0, 0.6};
  req.goal = {1.2, 0.0, 1.4};
  req.start_keep_points = hullAt(req.start);
  const CorridorResult r = CorridorBuilder(cfg).build(*map, req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(checkCorridor(*map, req, r), "");
  const double h = 0.5 * map->resolution();
  for (const auto& p : r.polyhedra)
    for (const auto& c : map->occupiedVoxelCentres())
      for (int k = 0; k < 8; ++k) {
        Eigen::Vector3d q = c;
        for (int a = 0; a < 3; ++a) q(a) += ((k >> a) & 1 ? h : -h);
        ASSERT_GE(p.maxViolation(q), 0.05 - 1e-9);
      }
}

TEST(CorridorBuilder, StartEqualsGoal) {
  const auto map = OccupancyMap::fromSpec(s1Spec());
  CorridorRequest req;
  req.start = req.goal = {-1.0, 0.0, 0.6};
  req.goal_keep_points = hullAt(req.goal);
  const CorridorResult r = CorridorBuilder(CorridorConfig{}).build(*map, req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.polyhedra.size(), 1u);
  EXPECT_EQ(checkCorridor(*map, req, r), "");
}

TEST(CorridorBuilder, StartInsideTheInflationMarginEscapes) {
  const auto map = OccupancyMap::fromSpec(s1Spec());
  CorridorRequest req;
  req.start = {-0.25, 0.0, 0.6};  // 0.25 m from the wall, inflation 0.4 m
  req.goal = {1.2, 0.0, 1.4};
  const CorridorResult r = CorridorBuilder(CorridorConfig{}).build(*map, req);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(checkCorridor(*map, req, r), "");
}

namespace {
// A full-height wall at x in [0, 0.4] with one opening, y in [-half_width, half_width] and
// z in [0.5, 1.5].
MapSpec wallWithOpening(double half_width) {
  MapSpec spec;
  spec.boxes.push_back({{0.0, -3.5, -0.5}, {0.4, -half_width, 3.0}, 0.0});
  spec.boxes.push_back({{0.0, half_width, -0.5}, {0.4, 3.5, 3.0}, 0.0});
  spec.boxes.push_back({{0.0, -half_width, -0.5}, {0.4, half_width, 0.5}, 0.0});
  spec.boxes.push_back({{0.0, -half_width, 1.5}, {0.4, half_width, 3.0}, 0.0});
  return spec;
}
}  // namespace

TEST(CorridorBuilder, CacheFollowsMapChanges) {
  auto map = OccupancyMap::fromSpec(wallWithOpening(0.8));
  const CorridorBuilder builder{CorridorConfig{}};
  CorridorRequest req;
  req.start = {-1.5, 0.0, 1.0};
  req.goal = {1.5, 0.0, 1.0};
  builder.prepare(*map);
  ASSERT_TRUE(builder.build(*map, req).ok());
  map->addBox({{0.0, -0.8, 0.5}, {0.4, 0.8, 1.5}, 0.0});  // close the opening
  EXPECT_EQ(builder.build(*map, req).status, CorridorStatus::kUnreachable);
}

TEST(CorridorBuilder, UnreachableAcrossFreeRegionsAnsweredBeforeTheSearch) {
  // A wall with a 1.2 m x 1.0 m opening: passable at 0.4 m clearance, not at 0.6 m (the
  // inflated opening closes), and closed for both after a map change. A search time limit of
  // a nanosecond would turn any search into kTimeout: kUnreachable with the regions' reason
  // shows the free components of the cached inflated grid answered first.
  auto map = OccupancyMap::fromSpec(wallWithOpening(0.6));
  CorridorRequest req;
  req.start = {-1.5, 0.0, 1.0};
  req.goal = {1.5, 0.0, 1.0};
  CorridorConfig wide, narrow;
  wide.inflation_radius = 0.6;
  wide.jps_time_limit_s = 1e-9;
  narrow.inflation_radius = 0.4;
  const CorridorBuilder at06{wide}, at04{narrow};
  const CorridorResult ok = at04.build(*map, req);
  ASSERT_TRUE(ok.ok()) << ok.reason;
  EXPECT_EQ(checkCorridor(*map, req, ok), "");
  const CorridorResult far = at06.build(*map, req);
  EXPECT_EQ(far.status, CorridorStatus::kUnreachable) << far.reason;
  EXPECT_NE(far.reason.find("different free regions"), std::string::npos) << far.reason;
  EXPECT_TRUE(far.polyhedra.empty());
  // Same side of the wall at 0.6 m: one region, searched (and found) as before.
  CorridorConfig wide_search = wide;
  wide_search.jps_time_limit_s = 1.0;
  CorridorRequest same = req;
  same.goal = {-1.5, 2.0, 1.5};
  EXPECT_TRUE(CorridorBuilder(wide_search).build(*map, same).ok());
  // Close the opening: the cached components follow the new revision.
  map->addBox({{0.0, -0.6, 0.5}, {0.4, 0.6, 1.5}, 0.0});
  CorridorConfig narrow_fast = narrow;
  narrow_fast.jps_time_limit_s = 1e-9;
  const CorridorBuilder at04_fast{narrow_fast};
  at04_fast.prepare(*map);
  for (const CorridorBuilder* b : {&at04, &at04_fast}) {
    const CorridorResult closed = b->build(*map, req);
    EXPECT_EQ(closed.status, CorridorStatus::kUnreachable) << closed.reason;
    EXPECT_NE(closed.reason.find("different free regions"), std::string::npos) << closed.reason;
  }
}

TEST(SharedMap, RegistryAndLocking) {
  auto a = SharedMap::registry("test_map");
  EXPECT_EQ(a, SharedMap::registry("test_map"));
  EXPECT_NE(a, SharedMap::registry("other_map"));
  EXPECT_FALSE(a->read());
  EXPECT_FALSE(a->modify([](OccupancyMap&) {}));
  a->reset(OccupancyMap::fromSpec(s1Spec()));
  {
    auto r1 = a->read();
    auto r2 = a->read();  // shared: two readers at once
    ASSERT_TRUE(r1 && r2);
    EXPECT_EQ(&*r1, &*r2);
  }
  EXPECT_TRUE(a->modify([](OccupancyMap& m) { m.clear(); }));
  EXPECT_EQ(a->read()->numOccupied(), 0u);
}
