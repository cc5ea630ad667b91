// Issue 11's property test at scale: on >= 200 seeded random box worlds per envelope (sizes
// and positions off the voxel grid, yawed boxes, random free starts, end-effector goals with
// no, fixed and range directions) every SUCCESS passes the exact audit: the rotated hull
// never comes closer than 0 to a box or an occupied voxel, checked every 2 ms independently
// of the planner's own 10 ms gate. Also: the gate itself (a required clearance is met or the
// failure names it) and the up-front refusal of a start hull outside the map.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/scenes/random_world.h"

using namespace am_planning;

namespace {

struct SweepResult {
  int instances{0}, successes{0}, unsafe{0};
  int successes_by_mode[3]{0, 0, 0}, instances_by_mode[3]{0, 0, 0};
  double min_separation{TrajectoryAudit::kSeparationCap};
  std::map<std::string, int> failures;
};

SweepResult sweep(Envelope envelope, uint32_t first_seed, int worlds) {
  const RobotConfig robot;
  PlannerConfig cfg;
  cfg.envelope = envelope;
  // A cap generous enough that load only ever turns a success into time_limit, never the
  // other way round; the safety verdict below does not depend on it.
  cfg.max_solve_time_s = 10.0;
  cfg.corridor.jps_time_limit_s = 10.0;
  const CoupledPlanner planner(robot, cfg);
  std::vector<SafetyVerdict> verdicts(static_cast<size_t>(worlds));
  std::vector<PlanStatus> status(static_cast<size_t>(worlds), PlanStatus::kInvalidRequest);
  std::vector<int> modes(static_cast<size_t>(worlds), -1);
  std::vector<std::string> why(static_cast<size_t>(worlds));
  std::atomic<int> next{0};
  auto work = [&]() {
    for (int i = next++; i < worlds; i = next++) {
      const RandomWorld w = makeRandomWorld(first_seed + static_cast<uint32_t>(i), robot);
      if (!w.valid) continue;
      const auto map = am_mapping::OccupancyMap::fromSpec(w.map);
      const PlanResult r = planner.plan(w.request, *map);
      modes[size_t(i)] = static_cast<int>(w.request.goal.mode);
      status[size_t(i)] = r.status;
      why[size_t(i)] = r.reason;
      verdicts[size_t(i)] = judgePlan(robot, cfg, w, *map, r, 0.002);
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  SweepResult s;
  for (int i = 0; i < worlds; ++i) {
    const int m = modes[size_t(i)];
    if (m < 0) continue;
    ++s.instances;
    ++s.instances_by_mode[m];
    const SafetyVerdict& v = verdicts[size_t(i)];
    if (v.success) {
      ++s.successes;
      ++s.successes_by_mode[m];
      s.min_separation = std::min({s.min_separation, v.min_box_separation_m, v.min_voxel_separation_m});
      if (v.unsafe) {
        ++s.unsafe;
        ADD_FAILURE() << "seed " << first_seed + i << ": unsafe success: " << v.audit_violation;
      }
      EXPECT_EQ(v.audit_violation, "") << "seed " << first_seed + i;
    } else {
      ++s.failures[toString(status[size_t(i)])];
      EXPECT_FALSE(why[size_t(i)].empty()) << "seed " << first_seed + i;
    }
  }
  std::printf("%s: %d of %d random worlds planned (%.1f %%; none %d/%d, fixed %d/%d, range %d/%d), %d unsafe, "
              "smallest separation %.4f m; failures:",
              envelope == Envelope::kSphere ? "sphere" : "polyhedron", s.successes, s.instances,
              100.0 * s.successes / std::max(1, s.instances), s.successes_by_mode[0], s.instances_by_mode[0],
              s.successes_by_mode[1], s.instances_by_mode[1], s.successes_by_mode[2], s.instances_by_mode[2], s.unsafe,
              s.min_separation);
  for (const auto& f : s.failures) std::printf(" %s %d", f.first.c_str(), f.second);
  std::printf("\n");
  return s;
}

}  // namespace

TEST(RandomWorlds, EverySuccessIsSafeBothEnvelopes) {
  const SweepResult poly = sweep(Envelope::kPolyhedron, 5000, 210);
  const SweepResult sphere = sweep(Envelope::kSphere, 5000, 210);
  EXPECT_GE(poly.instances, 200);
  EXPECT_EQ(poly.unsafe, 0);
  EXPECT_EQ(sphere.unsafe, 0);
  EXPECT_GE(poly.min_separation, 0.0);
  EXPECT_GE(sphere.min_separation, 0.0);
  // Regression floors, far below what is measured (about 90 % and 40 %): a planner that
  // fails most open worlds is broken even when it is safe.
  EXPECT_GE(poly.successes, poly.instances * 7 / 10);
  EXPECT_GE(sphere.successes, sphere.instances / 5);
  // The polyhedron envelope is never the more conservative one.
  EXPECT_GE(poly.successes, sphere.successes);
  for (int m = 0; m < 3; ++m) EXPECT_GT(poly.successes_by_mode[m], 0) << "direction mode " << m;
}

TEST(RandomWorlds, TwoThreadSweepSmall) {
  // The same two-thread sweep (one planner shared by both threads) on a few worlds: the
  // ThreadSanitizer run of make sanitize uses this one.
  const SweepResult s = sweep(Envelope::kPolyhedron, 7000, 12);
  EXPECT_EQ(s.unsafe, 0);
  EXPECT_GT(s.successes, 0);
}

TEST(RandomWorlds, AnEndPoseTheCorridorCannotHoldIsNeverChosen) {
  // Issue 19: on these worlds (seeds 7000 .. 8999 of the default sweep) the end pose passed
  // the end-pose check and the decomposition then failed ("keep points with segment ..
  // cannot be separated from the occupied voxel"). Each now plans, or is refused as
  // goal_in_collision with the reason, never no_corridor.
  const RobotConfig robot;
  const CoupledPlanner planner(robot, PlannerConfig());
  for (const uint32_t seed : {7485u, 7582u, 8013u, 8070u, 8172u, 8284u, 8346u, 8473u, 8502u, 8603u, 8606u, 8608u}) {
    const RandomWorld w = makeRandomWorld(seed, robot);
    ASSERT_TRUE(w.valid) << seed;
    const auto map = am_mapping::OccupancyMap::fromSpec(w.map);
    const PlanResult r = planner.plan(w.request, *map);
    EXPECT_NE(r.status, PlanStatus::kNoCorridor) << "seed " << seed << ": " << r.reason;
    if (r.status == PlanStatus::kGoalInCollision) {
      EXPECT_NE(r.reason.find("end poses tried"), std::string::npos) << r.reason;
    } else {
      EXPECT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.status) << ": " << r.reason;
    }
  }
}

TEST(RandomWorlds, GeneratorIsSeededAndOffGrid) {
  const RobotConfig robot;
  const RandomWorld a = makeRandomWorld(42, robot), b = makeRandomWorld(42, robot), c = makeRandomWorld(43, robot);
  ASSERT_TRUE(a.valid);
  ASSERT_EQ(a.map.boxes.size(), b.map.boxes.size());
  EXPECT_EQ(a.map.boxes[0].min, b.map.boxes[0].min);
  EXPECT_EQ(a.request.start.position, b.request.start.position);
  EXPECT_NE(a.request.start.position, c.request.start.position);
  int yawed = 0, off_grid = 0, boxes = 0;
  for (uint32_t s = 0; s < 50; ++s)
    for (const auto& box : makeRandomWorld(s, robot).map.boxes) {
      ++boxes;
      yawed += box.yaw != 0.0;
      const double fx = box.min.x() / 0.1 - std::round(box.min.x() / 0.1);
      off_grid += std::abs(fx) > 1e-3;
      EXPECT_GE(box.min.z(), -0.6);
    }
  EXPECT_GT(yawed, boxes / 4);
  EXPECT_GT(off_grid, boxes * 9 / 10);
  EXPECT_EQ(makeRandomWorld(0, robot).request.goal.mode, DirectionMode::kNone);
  EXPECT_EQ(makeRandomWorld(1, robot).request.goal.mode, DirectionMode::kFixed);
  EXPECT_EQ(makeRandomWorld(2, robot).request.goal.mode, DirectionMode::kRange);
}

TEST(AuditGate, RequiredClearanceIsMetOrNamed) {
  // S1's wall; the plain plan keeps about 6 cm. Asking the audit for 10 cm makes the planner
  // repair (re-solve with a larger margin): the success then keeps 10 cm from the box itself.
  const RobotConfig robot;
  am_mapping::MapSpec spec;
  spec.boxes.push_back({Eigen::Vector3d(0.0, -1.2, -0.6), Eigen::Vector3d(0.6, 1.2, 1.2), 0.0});
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  PlanRequest req;
  req.start.position = {-1.0, 0.0, 0.6};
  req.goal.position = {1.6, 0.0, 1.2};
  PlannerConfig cfg;
  cfg.max_solve_time_s = 60.0;
  cfg.corridor.jps_time_limit_s = 60.0;
  const PlanResult plain = CoupledPlanner(robot, cfg).plan(req, *map);
  ASSERT_TRUE(plain.ok()) << plain.reason;
  EXPECT_EQ(plain.stats.audit_repairs, 0);
  EXPECT_TRUE(plain.stats.audit.passed(cfg.audit));
  EXPECT_EQ(plain.stats.audit.boxes_checked, 1);
  // The box is the map's whole geometry: the audit checks it, not its voxels (issue 19). The
  // same voxels without the box (a map rebuilt from its octree) are audited as voxels.
  EXPECT_FALSE(plain.stats.audit.voxels_checked);
  const auto voxels = am_mapping::OccupancyMap::fromOctreeBytes(map->octreeBytes(), map->boundsMin(), map->boundsMax());
  const PlanResult on_voxels = CoupledPlanner(robot, cfg).plan(req, *voxels);
  ASSERT_TRUE(on_voxels.ok()) << on_voxels.reason;
  EXPECT_TRUE(on_voxels.stats.audit.voxels_checked);
  EXPECT_EQ(on_voxels.stats.audit.boxes_checked, 0);
  EXPECT_GE(on_voxels.stats.audit.min_voxel_separation_m, 0.0);
  EXPECT_LT(plain.stats.audit.min_box_separation_m, 0.1);
  EXPECT_GE(plain.stats.audit.min_box_separation_m, 0.0);

  cfg.audit.separation_m = 0.1;
  const PlanResult strict = CoupledPlanner(robot, cfg).plan(req, *map);
  if (strict.ok()) {
    EXPECT_GE(strict.stats.audit_repairs, 1);
    AuditGeometry geo;
    geo.boxes = spec.boxes;
    geo.map = map.get();
    const TrajectoryAudit a = auditTrajectory(robot, cfg.limits, req, strict.trajectory, geo, 0.002);
    EXPECT_GE(a.min_box_separation_m, 0.1 - 2e-3);  // 10 ms gate vs 2 ms re-check
  } else {
    EXPECT_NE(strict.reason.find("audit:"), std::string::npos) << strict.reason;
  }
  cfg.audit.separation_m = -1.0;
  EXPECT_EQ(CoupledPlanner(robot, cfg).plan(req, *map).status, PlanStatus::kInvalidRequest);
}

TEST(AuditGate, StartHullOutsideTheMapIsRefusedWithTheExcess) {
  const RobotConfig robot;
  const auto map = am_mapping::OccupancyMap::fromSpec(am_mapping::MapSpec());
  PlanRequest req;
  req.start.position = {2.3, 0.0, 1.0};  // facing -x: the rotor tip behind is at x = 2.645, bounds end at 2.5
  req.start.yaw = M_PI;
  req.goal.position = {0.0, 0.0, 1.0};
  const PlanResult r = CoupledPlanner(robot, PlannerConfig()).plan(req, *map);
  EXPECT_EQ(r.status, PlanStatus::kStartInCollision);
  EXPECT_NE(r.reason.find("leaves the map bounds by 0.145"), std::string::npos) << r.reason;
}

TEST(TrajectoryAudit, SeparationIsSignedAndExact) {
  // A unit tetrahedron against a box: the gap along x, then the penetration depth.
  const std::vector<Eigen::Vector3d> tet = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const am_mapping::BoxObstacle box{{1.5, -1, -1}, {2.5, 1, 1}, 0.0};
  EXPECT_NEAR(hullBoxSeparation(tet, box), 0.5, 1e-12);
  const am_mapping::BoxObstacle overlap{{0.8, -1, -1}, {2.5, 1, 1}, 0.0};
  EXPECT_NEAR(hullBoxSeparation(tet, overlap), -0.2, 1e-12);
  // Across the slanted face x + y + z = 1: a box just beyond it along (1,1,1)/sqrt(3).
  const double d = 0.05, c = (1.0 + d * std::sqrt(3.0)) / 3.0 + 0.1;
  const am_mapping::BoxObstacle corner{{c, c, c}, {c + 1, c + 1, c + 1}, 0.0};
  EXPECT_NEAR(hullBoxSeparation(tet, corner), (3.0 * c - 1.0) / std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(hullIntersectsBox(tet, corner));
  // A yawed box that reaches into the tetrahedron's x extent: intersects.
  const am_mapping::BoxObstacle yawed{{0.6, -0.2, 0.0}, {1.4, 0.2, 0.2}, 0.7};
  EXPECT_LT(hullBoxSeparation(tet, yawed), 0.0);
  EXPECT_TRUE(hullIntersectsBox(tet, yawed));
}

namespace {

void expectSameAudit(const TrajectoryAudit& a, const TrajectoryAudit& b, const std::string& where) {
  EXPECT_EQ(a.samples, b.samples) << where;
  EXPECT_EQ(a.max_velocity_ratio, b.max_velocity_ratio) << where;
  EXPECT_EQ(a.max_acceleration_ratio, b.max_acceleration_ratio) << where;
  EXPECT_EQ(a.max_yaw_rate_ratio, b.max_yaw_rate_ratio) << where;
  EXPECT_EQ(a.max_joint_rate_ratio, b.max_joint_rate_ratio) << where;
  EXPECT_EQ(a.max_joint_limit_excess, b.max_joint_limit_excess) << where;
  EXPECT_EQ(a.box_collisions, b.box_collisions) << where;
  EXPECT_EQ(a.first_collision_t, b.first_collision_t) << where;
  EXPECT_EQ(a.min_box_separation_m, b.min_box_separation_m) << where;
  EXPECT_EQ(a.min_box_separation_t, b.min_box_separation_t) << where;
  EXPECT_EQ(a.path_length, b.path_length) << where;
  EXPECT_EQ(a.firstViolation(), b.firstViolation()) << where;
}

}  // namespace

TEST(TrajectoryAudit, BoundedSamplingEqualsVisitingEverySample) {
  // The bounded audit rules out groups of instants from their middle one; every figure must be
  // that of visiting every instant: on planned trajectories against their own boxes (clear),
  // and against the boxes grown by 0.1 and 0.25 m (the hull then meets them for a while:
  // collision counts, the first collision and the deepest instant), at 10 ms and 2 ms.
  const RobotConfig robot;
  PlannerConfig cfg;
  const CoupledPlanner planner(robot, cfg);
  int compared = 0;
  for (uint32_t seed = 7000; seed < 7040; ++seed) {
    const RandomWorld w = makeRandomWorld(seed, robot);
    if (!w.valid) continue;
    const auto map = am_mapping::OccupancyMap::fromSpec(w.map);
    const PlanResult r = planner.plan(w.request, *map);
    if (r.status != PlanStatus::kSuccess) continue;
    for (double grow : {0.0, 0.1, 0.25}) {
      AuditGeometry geo;
      for (am_mapping::BoxObstacle b : w.map.boxes) {
        b.min -= Eigen::Vector3d::Constant(grow);
        b.max += Eigen::Vector3d::Constant(grow);
        geo.boxes.push_back(b);
      }
      for (double dt : {0.01, 0.002}) {
        const TrajectoryAudit all =
            auditTrajectory(robot, cfg.limits, w.request, r.trajectory, geo, dt, AuditSampling::kEverySample);
        const TrajectoryAudit bounded =
            auditTrajectory(robot, cfg.limits, w.request, r.trajectory, geo, dt, AuditSampling::kBounded);
        expectSameAudit(bounded, all, "seed " + std::to_string(seed) + " grow " + std::to_string(grow));
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 120);
}
