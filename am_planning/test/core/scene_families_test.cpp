// Scene families (issue 12): the generators build what they promise (a known motion clear of
// every obstacle by the clearance, the request where it starts and ends), and on a few fixed
// seeds per family the planner succeeds and the result passes the exact audit (hull vs boxes,
// or vs voxels for the real map). Functional only: generous time caps, no timing.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <memory>
#include <string>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/scenes/scene_families.h"
#include "family_test_support.h"

using namespace am_planning;
namespace fam = am_planning::families;

namespace {

using am_planning::test::familyConfig;

/// The generator's promise, checked independently: the level hull along the known motion is
/// clear of the obstacles (grown by the clearance; for boxes also by one voxel), and the
/// request starts at the motion's start and asks for the EE where its end puts it. `clearance`
/// (m) when given replaces the families' promise (the yawed windows promise less).
void expectFeasibleByConstruction(const fam::FamilyConfig& fc, const fam::SceneInstance& s, double clearance = -1.0) {
  ASSERT_GE(s.witness.size(), 2u);
  ASSERT_TRUE(s.occupancy);
  const double clr =
      clearance >= 0.0 ? clearance : fc.clearance + (s.map.boxes.empty() ? 0.0 : s.map.resolution);
  const StartState& st = s.request.start;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(st.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (size_t k = 0; k + 1 < s.witness.size(); ++k)
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector3d x = s.witness[k] + (s.witness[k + 1] - s.witness[k]) * (i / 20.0);
      std::vector<Eigen::Vector3d> hull;
      for (const auto& v : robotHullVerticesBody(fc.robot, st.joints)) hull.push_back(x + R * v);
      ASSERT_TRUE(fam::hullClear(hull, s.obstacles(), clr)) << s.family << " seed " << s.seed << " at " << x.transpose();
      for (const auto& p : hull) ASSERT_TRUE(s.occupancy->inBounds(p));
    }
  EXPECT_LT((st.position - s.witness.front()).norm(), 1e-12);
  const ChainPoints arm = armForwardKinematics(fc.robot, st.joints);
  EXPECT_LT((s.request.goal.position - (s.witness.back() + R * arm.endEffector())).norm(), 1e-9);
  EXPECT_GT(s.route_length_m, 0.5);
}

/// Plans with the shipped defaults (generous caps) and audits the result exactly.
void expectPlannedSafely(const fam::FamilyConfig& fc, const fam::SceneInstance& s, PlanResult* out = nullptr) {
  const PlannerConfig pc = am_planning::test::generousPlannerConfig();
  const PlanResult r = CoupledPlanner(fc.robot, pc).plan(s.request, *s.occupancy);
  if (out) *out = r;
  ASSERT_TRUE(r.ok()) << s.family << " seed " << s.seed << " (" << s.label << "): " << toString(r.status) << ": "
                      << r.reason;
  // The exact audit against the scene's truth: its boxes, or the .bt voxels.
  AuditGeometry geo;
  geo.boxes = s.map.boxes;
  if (s.map.boxes.empty()) geo.map = s.occupancy.get();
  const TrajectoryAudit a = auditTrajectory(fc.robot, pc.limits, s.request, r.trajectory, geo, 0.005);
  EXPECT_EQ(a.box_collisions, 0) << s.family << " seed " << s.seed << " at t = " << a.first_collision_t;
  EXPECT_EQ(a.voxel_collisions, 0) << s.family << " seed " << s.seed << " at t = " << a.first_voxel_collision_t;
  EXPECT_GT(s.map.boxes.empty() ? a.min_voxel_separation_m : a.min_box_separation_m, 0.0);
  EXPECT_TRUE(a.limitsWithin(0.01)) << s.family << " seed " << s.seed;
  EXPECT_LT(a.ee_position_error, 1e-3) << s.family << " seed " << s.seed;
  EXPECT_LT(a.start_error, 1e-6);
  if (s.request.goal.mode == DirectionMode::kFixed) {
    EXPECT_LT(a.ee_direction_error_deg, 0.1);
  } else if (s.request.goal.mode == DirectionMode::kRange) {
    EXPECT_LT(a.ee_direction_range_excess, 1e-6);
  }
  EXPECT_GT(r.stats.search_clearance_m, 0.0);
}

/// The repository's copy of the real map (am_mapping/test/data/geb079.bt): as loaded (unknown
/// space free), the same with unknown space marked occupied, and the spec of its extent.
struct Geb079 {
  std::shared_ptr<const am_mapping::OccupancyMap> free_map;
  std::shared_ptr<am_mapping::OccupancyMap> occ;
  am_mapping::MapSpec spec;
  Geb079() {
    const std::string file = std::string(AM_CONFIG_DIR) + "/../am_mapping/test/data/geb079.bt";
    free_map = am_mapping::OccupancyMap::loadBt(file);
    occ = am_mapping::OccupancyMap::loadBt(file);
    unknown = occ->markUnknownOccupied(occ->tree());
    spec.bounds_min = free_map->boundsMin();
    spec.bounds_max = free_map->boundsMax();
    spec.resolution = free_map->resolution();
  }
  std::size_t unknown{0};  ///< voxels marked occupied in `occ`
  /// A route of >= 15 m along the hallway drawn with unknown space free.
  fam::SceneInstance freeRoute(const fam::FamilyConfig& fc, uint32_t seed) const {
    return fam::RouteGenerator(fc, "building", spec, free_map, 15.0, Eigen::Vector3d(-5.6, 0.0, 1.1), 0.4).make(seed, false);
  }
};

}  // namespace

TEST(SceneFamilies, GeneratorsAreFeasibleByConstructionAndSeeded) {
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    expectFeasibleByConstruction(fc, fam::makeWindow(fc, seed, (seed % 4) / 3.0));
    expectFeasibleByConstruction(fc, fam::makeRecess(fc, seed, seed % 2 == 0));
    expectFeasibleByConstruction(fc, fam::makeRecess(fc, seed, seed % 2 == 1, fam::RecessKind::kDeepBay, (seed % 4) / 3.0));
    expectFeasibleByConstruction(fc, fam::makeRecess(fc, seed, seed % 2 == 1, fam::RecessKind::kWallHole, (seed % 4) / 3.0));
    expectFeasibleByConstruction(fc, fam::makeRecess(fc, seed, seed % 2 == 1, fam::RecessKind::kUnderTable, (seed % 4) / 3.0));
    expectFeasibleByConstruction(fc, fam::makePillars(fc, seed, 0.1 + 0.05 * seed));
    expectFeasibleByConstruction(fc, fam::makeSlalom(fc, seed, 1 + static_cast<int>(seed)));
  }
  // Same seed, same scene.
  const fam::SceneInstance a = fam::makePillars(fc, 7, 0.4), b = fam::makePillars(fc, 7, 0.4);
  ASSERT_EQ(a.map.boxes.size(), b.map.boxes.size());
  for (size_t i = 0; i < a.map.boxes.size(); ++i) EXPECT_EQ(a.map.boxes[i].min, b.map.boxes[i].min);
  EXPECT_EQ(a.request.goal.position, b.request.goal.position);
}

TEST(SceneFamilies, WindowsAreFlownThrough) {
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed : {11u, 12u, 13u}) expectPlannedSafely(fc, fam::makeWindow(fc, seed, (seed - 11) / 2.0));
}

TEST(SceneFamilies, YawedWindowsAreFlownThrough) {
  // Issue 19's family: the level hull (0.69 m across the rotors) straight through the middle
  // of the window, clear of the true wall by 5 cm (a 0.8 m window leaves 5.5 cm a side).
  // Planned here: the 1.0 m window at wall yaws 0, 3 pi/16, 5 pi/16 and pi/2, and the 0.8 m one
  // at yaw 0 (every cell edge on the wall). Issue 19's target, every window of 0.8 m and wider
  // at every yaw k pi/16, is measured by am_bench_families --family window_yawed.
  const fam::FamilyConfig fc = familyConfig();
  for (const int k : {0, 3, 5, 8}) {
    const fam::SceneInstance s = fam::makeYawedWindow(fc, 1.0, k * M_PI / 16.0);
    expectFeasibleByConstruction(fc, s, 0.05);
    EXPECT_NEAR(s.request.start.yaw, k * M_PI / 16.0, 1e-12);
    expectPlannedSafely(fc, s);
  }
  const fam::SceneInstance narrow = fam::makeYawedWindow(fc, 0.8, 0.0);
  expectFeasibleByConstruction(fc, narrow, 0.05);
  expectPlannedSafely(fc, narrow);
  // An opening the level hull does not pass is not made.
  EXPECT_THROW(fam::makeYawedWindow(fc, 0.7, 0.0), std::runtime_error);
}

TEST(SceneFamilies, RecessGoalsAreReachedWithFixedAndRangeDirections) {
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed : {21u, 22u, 23u, 24u}) expectPlannedSafely(fc, fam::makeRecess(fc, seed, seed % 2 == 0));
}

TEST(SceneFamilies, DeepRecessGoalsAreReachedAlongTheApproach) {
  // Recesses the hull enters (EE 0.2-0.45 m in): a deep shelf bay, a hole through a thick wall
  // and the room under a table, generous and tightest openings, fixed and range directions.
  const fam::FamilyConfig fc = familyConfig();
  uint32_t seed = 71;
  for (fam::RecessKind kind : {fam::RecessKind::kDeepBay, fam::RecessKind::kWallHole, fam::RecessKind::kUnderTable})
    for (double sweep : {0.0, 1.0}) {
      const fam::SceneInstance s = fam::makeRecess(fc, seed, seed % 2 == 0, kind, sweep);
      ++seed;
      SCOPED_TRACE(std::string(fam::toString(kind)) + ": " + s.label);
      expectFeasibleByConstruction(fc, s);
      // The known motion ends moving along the approach axis, the EE ahead of the body on it.
      const Eigen::Vector3d dir = (s.witness.back() - s.witness[s.witness.size() - 2]).normalized();
      EXPECT_GT(dir.dot(s.request.goal.position - s.witness.back()), 0.0);
      expectPlannedSafely(fc, s);
    }
}

TEST(SceneFamilies, TightRecessesWithADirectionRange) {
  // The tightest openings with a direction range around the recess axis, seeds that failed
  // before the end pose could lie on the axis itself and before the last polyhedron held the
  // pre-approach (deep bay 5019: SLSQP infeasible; hole 5055: time limit; hole 5059).
  const fam::FamilyConfig fc = familyConfig();
  for (const auto& [seed, kind] : {std::make_pair(5019u, fam::RecessKind::kDeepBay),
                                   std::make_pair(5055u, fam::RecessKind::kWallHole),
                                   std::make_pair(5059u, fam::RecessKind::kWallHole)}) {
    const fam::SceneInstance s = fam::makeRecess(fc, seed, true, kind, 1.0);
    SCOPED_TRACE(s.label);
    expectPlannedSafely(fc, s);
  }
}

TEST(SceneFamilies, TightRecessesAgainstTheTrueBoxes) {
  // Issue 19: the smallest openings of the recesses the hull enters, with 3 cm from the true
  // boxes and no voxel more (the map is exact geometry): a deep bay, a hole, a table.
  fam::FamilyConfig fc = familyConfig();
  fc.clearance = 0.03;
  fc.voxel_slack = false;
  uint32_t seed = 5000;
  for (const fam::RecessKind kind : {fam::RecessKind::kDeepBay, fam::RecessKind::kWallHole, fam::RecessKind::kUnderTable}) {
    const fam::SceneInstance s = fam::makeRecess(fc, seed, seed % 2 == 1, kind, 1.0);
    seed += 5;
    expectFeasibleByConstruction(fc, s, 0.03);
    EXPECT_TRUE(s.occupancy->exactGeometry());
    expectPlannedSafely(fc, s);
  }
}

TEST(SceneFamilies, ShelfBayOfIssue12IsReached) {
  // Issue 19's shelf bay: a 0.6 x 0.4 x 0.5 m bay (width x height x depth) in a block, the EE
  // goal 0.1 m inside, the direction into the bay; once a solver_failure ("constraint
  // refinement did not settle"). Also with the whole scene turned by 0.4 rad (off the grid).
  const fam::FamilyConfig fc = familyConfig();
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> local = {
      {{0.0, -2.5, -0.2}, {0.8, 2.5, 1.2}}, {{0.0, -2.5, 1.6}, {0.8, 2.5, 2.8}}, {{0.0, -2.5, 1.2}, {0.8, -0.3, 1.6}},
      {{0.0, 0.3, 1.2}, {0.8, 2.5, 1.6}},   {{0.5, -0.3, 1.2}, {0.8, 0.3, 1.6}}};
  for (const double heading : {0.0, 0.4}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    fam::SceneInstance s;
    s.family = "shelf_bay";
    s.map.bounds_min = Eigen::Vector3d(-4.0, -3.0, 0.0);
    s.map.bounds_max = Eigen::Vector3d(1.5, 3.0, 2.6);
    for (const auto& [lo, hi] : local) {
      const Eigen::Vector3d c = R * (0.5 * (lo + hi)), h = 0.5 * (hi - lo);
      s.map.boxes.push_back({c - h, c + h, heading});
    }
    s.request.start.position = R * Eigen::Vector3d(-2.5, 0.0, 1.6);
    s.request.start.yaw = heading;
    s.request.start.joints = Eigen::Vector2d(0.53, -0.53);
    s.request.goal.position = R * Eigen::Vector3d(0.1, 0.0, 1.4);
    s.request.goal.mode = DirectionMode::kFixed;
    s.request.goal.direction = R * Eigen::Vector3d::UnitX();
    s.occupancy = am_mapping::OccupancyMap::fromSpec(s.map);
    expectPlannedSafely(fc, s);
  }
}

TEST(SceneFamilies, RecessWithNoRoomForTheHullIsAGoalInCollision) {
  // The deep bay with a block filling it up to 8 cm before the EE goal: no end pose fits (the
  // arm reaches at most ~0.14 m past the rotors), so the answer is GOAL_IN_COLLISION with the
  // reason, not a solver failure, for both directions modes and both envelopes.
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed : {81u, 82u}) {
    fam::SceneInstance s = fam::makeRecess(fc, seed, seed == 82u, fam::RecessKind::kDeepBay, 0.5);
    const Eigen::Vector3d d = (s.witness.back() - s.witness[s.witness.size() - 2]).normalized();
    const Eigen::Vector3d g = s.request.goal.position;
    am_mapping::BoxObstacle b;
    b.min = b.max = g - 0.08 * d;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(g - 0.6 * d), Eigen::Vector3d(g - 0.08 * d)}) {
      b.min = b.min.cwiseMin(p);
      b.max = b.max.cwiseMax(p);
    }
    for (int c = 0; c < 3; ++c)
      if (std::abs(d(c)) < 0.5) b.min(c) -= 0.5, b.max(c) += 0.5;
    s.map.boxes.push_back(b);
    const std::unique_ptr<am_mapping::OccupancyMap> map = am_mapping::OccupancyMap::fromSpec(s.map);
    for (Envelope env : {Envelope::kPolyhedron, Envelope::kSphere}) {
      PlannerConfig pc;
      pc.envelope = env;
      const PlanResult r = CoupledPlanner(fc.robot, pc).plan(s.request, *map);
      EXPECT_EQ(r.status, PlanStatus::kGoalInCollision) << s.label << ": " << toString(r.status) << ": " << r.reason;
      EXPECT_NE(r.reason.find("no collision-free robot pose"), std::string::npos) << r.reason;
    }
  }
}

TEST(SceneFamilies, PillarForestsAreCrossed) {
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed : {31u, 32u}) expectPlannedSafely(fc, fam::makePillars(fc, seed, seed == 31 ? 0.2 : 0.45));
}

TEST(SceneFamilies, SlalomsAreFlown) {
  const fam::FamilyConfig fc = familyConfig();
  for (int k : {1, 2, 3}) expectPlannedSafely(fc, fam::makeSlalom(fc, 1033 + k, k));
}

TEST(SceneFamilies, PaperMapRoutes) {
  const fam::FamilyConfig fc = familyConfig();
  for (const char* name : {"s1", "s2a"}) {
    const io::Scenario sc = io::loadScenario(std::string(AM_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
    const std::shared_ptr<const am_mapping::OccupancyMap> map(am_mapping::OccupancyMap::fromSpec(sc.map));
    const fam::RouteGenerator gen(fc, std::string("paper_") + name, sc.map, map, 2.5, sc.request.start.position, 1e9);
    for (uint32_t seed : {51u, 52u}) {
      const fam::SceneInstance s = gen.make(seed, seed == 52u);
      expectFeasibleByConstruction(fc, s);
      expectPlannedSafely(fc, s);
    }
  }
}

TEST(SceneFamilies, BuildingRoute) {
  // The repository's copy of the real map (am_mapping/test/data), a route of >= 15 m along the
  // hallway; audited against the occupied voxels themselves.
  const fam::FamilyConfig fc = familyConfig();
  const Geb079 geb;
  const fam::SceneInstance s = geb.freeRoute(fc, 61);
  expectFeasibleByConstruction(fc, s);
  EXPECT_GE((s.witness.back() - s.witness.front()).norm(), 15.0);
  expectPlannedSafely(fc, s);
}

TEST(SceneFamilies, BuildingRoutesThroughOverlapsTooThinForTheHull) {
  // Routes whose first corridor has a junction where consecutive polyhedra overlap in a slab
  // the hull fits at no yaw (the search hugs a corner of the hallway): SLSQP ended infeasible
  // or ran out of time there. The corridor is grown again holding the hull along its segments.
  const fam::FamilyConfig fc = familyConfig();
  const Geb079 geb;
  for (uint32_t seed : {1004u, 1052u}) {
    const fam::SceneInstance s = geb.freeRoute(fc, seed);
    expectFeasibleByConstruction(fc, s);
    PlanResult r;
    expectPlannedSafely(fc, s, &r);
    EXPECT_TRUE(r.stats.corridor_regrown) << "seed " << seed;
  }
}

TEST(SceneFamilies, BuildingRouteWithUnknownSpaceOccupied) {
  // Unknown space taken as occupied: the routes are drawn on that map, so start, goal and the
  // known motion lie in observed free space (the known hallway around the anchor allows
  // about 10 m between start and goal, not 15: it ends at unobserved gaps). The plan must keep
  // out of every unobserved voxel too (the audit runs against the marked map), and the same
  // request on the map with unknown space free is planned as well (that policy only adds room).
  const fam::FamilyConfig fc = familyConfig();
  const Geb079 geb;
  ASSERT_GT(geb.unknown, 1000u);
  am_mapping::MapSpec spec = geb.spec;
  spec.unknown_occupied = true;
  const fam::RouteGenerator gen(fc, "building_unknown_occ", spec, geb.occ, 8.0, Eigen::Vector3d(-5.6, 0.0, 1.1), 0.4);
  const fam::SceneInstance s = gen.make(1006, false);
  expectFeasibleByConstruction(fc, s);
  EXPECT_GE((s.witness.back() - s.witness.front()).norm(), 8.0);
  // Every witness point is observed free in the file itself (not merely free when unknown is free).
  for (const auto& p : s.witness) {
    const octomap::OcTreeNode* n = geb.free_map->tree().search(p.x(), p.y(), p.z());
    ASSERT_NE(n, nullptr) << "unobserved witness point " << p.transpose();
    EXPECT_FALSE(geb.free_map->tree().isNodeOccupied(n));
  }
  expectPlannedSafely(fc, s);
  fam::SceneInstance as_free = s;
  as_free.occupancy = geb.free_map;
  expectPlannedSafely(fc, as_free);
}

TEST(SceneFamilies, UnknownSpaceOccupiedKeepsRoutesOutOfUnobservedSpace) {
  // A route drawn with unknown space free that crosses unobserved voxels, planned on the map
  // with them occupied: whatever the planner answers, a success never enters an unobserved voxel.
  const fam::FamilyConfig fc = familyConfig();
  const Geb079 geb;
  const fam::SceneInstance s = geb.freeRoute(fc, 61);
  int unobserved = 0;
  for (size_t k = 0; k + 1 < s.witness.size(); ++k)
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector3d p = s.witness[k] + (s.witness[k + 1] - s.witness[k]) * (i / 20.0);
      unobserved += geb.free_map->tree().search(p.x(), p.y(), p.z()) == nullptr ? 1 : 0;
    }
  ASSERT_GT(unobserved, 0) << "seed 61 no longer crosses unobserved space; pick another seed";
  PlannerConfig pc;
  pc.max_solve_time_s = 3.0;
  const PlanResult r = CoupledPlanner(fc.robot, pc).plan(s.request, *geb.occ);
  if (!r.ok()) {
    EXPECT_FALSE(r.reason.empty());
    return;
  }
  AuditGeometry geo;
  geo.map = geb.occ.get();
  const TrajectoryAudit a = auditTrajectory(fc.robot, pc.limits, s.request, r.trajectory, geo, 0.005);
  EXPECT_EQ(a.voxel_collisions, 0) << "enters an unobserved or occupied voxel at t = " << a.first_voxel_collision_t;
}
