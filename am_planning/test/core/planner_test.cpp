// The planner end to end on box worlds: every status path, and property tests over random
// worlds, starts and goals (limits, continuity, start state, goal reached, clearance, the hull
// against the boxes themselves).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "am_mapping/occupancy_map.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"

using namespace am_planning;
using am_mapping::BoxObstacle;
using am_mapping::MapSpec;

namespace {

/// Default planner config with generous wall-clock caps: a unit test's outcome must never
/// depend on the machine's load (valgrind, parallel builds). Only the time-limit status test
/// uses a cap, one so tiny that it always triggers.
PlannerConfig testConfig() {
  PlannerConfig cfg;
  cfg.max_solve_time_s = 60.0;
  cfg.corridor.jps_time_limit_s = 60.0;
  return cfg;
}

MapSpec wallWorld() {
  MapSpec spec;  // Scenario 1's map
  spec.boxes.push_back({Eigen::Vector3d(0.0, -1.2, -0.6), Eigen::Vector3d(0.6, 1.2, 1.2), 0.0});
  return spec;
}

PlanRequest s1Request() {
  PlanRequest r;
  r.start.position = {-1.0, 0.0, 0.6};
  r.start.joints = jointVector({0.6, -0.9});
  r.goal.position = {1.6, 0.0, 1.2};
  return r;
}

/// Checks every property a success must have; returns a failure description or "".
void expectValidPlan(const RobotConfig& robot, const PlannerConfig& cfg, const PlanRequest& req, const PlanResult& res,
                     const std::vector<BoxObstacle>& boxes) {
  ASSERT_TRUE(res.ok()) << res.reason;
  const CoupledTrajectory& tr = res.trajectory;
  const TrajectoryAudit a = auditTrajectory(robot, cfg.limits, req, tr, boxes, 1e-3);
  EXPECT_TRUE(a.limitsWithin(0.01)) << "v " << a.max_velocity_ratio << " a " << a.max_acceleration_ratio << " yaw "
                                    << a.max_yaw_rate_ratio << " joint " << a.max_joint_rate_ratio << " limit "
                                    << a.max_joint_limit_excess;
  EXPECT_LT(a.start_error, 1e-9);
  EXPECT_LT(a.end_rate, 1e-8);
  EXPECT_LT(a.ee_position_error, 1e-6);
  EXPECT_EQ(a.box_collisions, 0) << "first at t = " << a.first_collision_t;
  EXPECT_GE(res.stats.min_clearance_m, cfg.safety_margin - 1e-4);
  EXPECT_NEAR(res.stats.arrival_time_s, tr.duration(), 1e-9);
  EXPECT_GT(res.stats.iterations, 0);
  // Continuity of position (C^4), yaw and joints (C^2) across the segment joints.
  double t = 0.0;
  for (int i = 0; i + 1 < tr.position.numSegments(); ++i) {
    t += tr.position.segments()[i].duration;
    for (int k = 0; k <= 4; ++k)
      EXPECT_LT((tr.position.evaluate(t - 1e-9, k) - tr.position.evaluate(t + 1e-9, k)).norm(), 1e-4) << "x^(" << k << ")";
    for (int k = 0; k <= 2; ++k) {
      EXPECT_LT((tr.yaw.evaluate(t - 1e-9, k) - tr.yaw.evaluate(t + 1e-9, k)).norm(), 1e-5);
      EXPECT_LT((tr.joints.evaluate(t - 1e-9, k) - tr.joints.evaluate(t + 1e-9, k)).norm(), 1e-5);
    }
  }
}

}  // namespace

TEST(Planner, Scenario1SucceedsWithAllProperties) {
  const RobotConfig robot;
  PlannerConfig cfg = testConfig();
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  const PlanRequest req = s1Request();
  const PlanResult res = CoupledPlanner(robot, cfg).plan(req, *map);
  expectValidPlan(robot, cfg, req, res, spec.boxes);
  EXPECT_LE(res.stats.arrival_time_s, 14.67);
  EXPECT_LE(res.stats.path_length_m, 3.60);
  // The initial guess lies more than the first screen's 0.4 m from the middle polyhedron's
  // ceiling: without a row per face at the waypoints, the first SLSQP round crossed it by 0.7 m
  // and a second round (a dense-check refinement) had to bring the plan back.
  EXPECT_EQ(res.stats.refinements, 0);
  EXPECT_LE(res.stats.iterations, 30);
}

TEST(Planner, FixedDirectionIsExactAndRangeIsHonoured) {
  const RobotConfig robot;
  PlannerConfig cfg = testConfig();
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  PlanRequest req = s1Request();
  req.goal.mode = DirectionMode::kFixed;
  req.goal.direction = Eigen::Vector3d(1.0, 0.3, -0.2).normalized();
  PlanResult res = CoupledPlanner(robot, cfg).plan(req, *map);
  expectValidPlan(robot, cfg, req, res, spec.boxes);
  const CoupledState e = res.trajectory.sample(robot, res.trajectory.duration());
  EXPECT_LT((e.ee_direction - req.goal.direction).norm(), 1e-6);

  req.goal.mode = DirectionMode::kRange;
  req.goal.direction_min = {0.7, -0.7, -0.4};
  req.goal.direction_max = {1.0, -0.3, 0.0};
  res = CoupledPlanner(robot, cfg).plan(req, *map);
  expectValidPlan(robot, cfg, req, res, spec.boxes);
  const CoupledState r = res.trajectory.sample(robot, res.trajectory.duration());
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(r.ee_direction(c), req.goal.direction_min(c) - 1e-9);
    EXPECT_LE(r.ee_direction(c), req.goal.direction_max(c) + 1e-9);
  }
}

TEST(Planner, MovingStartIsContinued) {
  // A replan from a moving reference state starts exactly on it.
  const RobotConfig robot;
  PlannerConfig cfg = testConfig();
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  PlanRequest req = s1Request();
  req.start.velocity = {0.3, 0.1, 0.1};
  req.start.acceleration = {0.2, 0.0, -0.1};
  req.start.yaw_rate = 0.02;
  req.start.joint_rates = jointVector({0.05, -0.05});
  const PlanResult res = CoupledPlanner(robot, cfg).plan(req, *map);
  expectValidPlan(robot, cfg, req, res, spec.boxes);
}

TEST(Planner, StatusPaths) {
  const RobotConfig robot;
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  auto run = [&](const PlanRequest& req, const PlannerConfig& cfg) { return CoupledPlanner(robot, cfg).plan(req, *map); };
  const PlannerConfig cfg = testConfig();
  {
    PlanRequest r = s1Request();
    r.goal.position.x() = NAN;
    const PlanResult res = run(r, cfg);
    EXPECT_EQ(res.status, PlanStatus::kInvalidRequest);
    EXPECT_FALSE(res.reason.empty());
  }
  {
    PlannerConfig bad = cfg;
    bad.weights.time = 0.0;  // no time penalty: T runs away (paper Table III)
    EXPECT_EQ(run(s1Request(), bad).status, PlanStatus::kInvalidRequest);
  }
  {
    PlanRequest r = s1Request();
    r.goal.position = {1.6, 0.0, 5.0};  // above the map
    const PlanResult res = run(r, cfg);
    EXPECT_EQ(res.status, PlanStatus::kGoalOutOfWorkspace) << res.reason;
  }
  {
    PlanRequest r = s1Request();
    r.goal.mode = DirectionMode::kFixed;
    r.goal.direction = {0.0, 0.0, 1.0};  // straight up: theta1 + theta2 = -pi/2 < -0.6
    const PlanResult res = run(r, cfg);
    EXPECT_EQ(res.status, PlanStatus::kGoalOutOfWorkspace) << res.reason;
    EXPECT_NE(res.reason.find("direction"), std::string::npos);
  }
  {
    PlanRequest r = s1Request();
    r.goal.mode = DirectionMode::kRange;
    r.goal.direction_min = {0.8, 0.8, 0.0};  // no unit vector has both a_x, a_y >= 0.8
    r.goal.direction_max = {1.0, 1.0, 0.1};
    EXPECT_EQ(run(r, cfg).status, PlanStatus::kGoalOutOfWorkspace);
  }
  {
    PlanRequest r = s1Request();
    r.goal.position = {0.3, 0.0, 0.6};  // inside the wall
    const PlanResult res = run(r, cfg);
    EXPECT_EQ(res.status, PlanStatus::kGoalInCollision) << res.reason;
  }
  {
    PlanRequest r = s1Request();
    r.start.position = {-0.2, 0.0, 0.6};  // rotor tip inside the wall
    const PlanResult res = run(r, cfg);
    EXPECT_EQ(res.status, PlanStatus::kStartInCollision) << res.reason;
  }
  {
    PlannerConfig c = cfg;
    c.max_iterations = 3;
    const PlanResult res = run(s1Request(), c);
    EXPECT_EQ(res.status, PlanStatus::kIterationLimit) << res.reason;
    EXPECT_TRUE(res.trajectory.empty());
  }
  {
    PlannerConfig c = cfg;
    c.max_solve_time_s = 1e-9;  // over before the first check: deterministic
    const PlanResult res = run(s1Request(), c);
    EXPECT_EQ(res.status, PlanStatus::kTimeLimit) << res.reason;
  }
  {
    // Flying at full speed at the wall, 0.4 m away: it cannot stop in time (v^2 / 2a = 1.1 m).
    PlanRequest r = s1Request();
    r.start.position = {-0.8, 0.0, 0.6};
    r.start.velocity = {1.5, 0.0, 0.0};
    r.goal.position = {-2.0, 0.0, 0.6};
    PlannerConfig c = cfg;
    c.max_extra_segments = 1;
    const PlanResult res = run(r, c);
    EXPECT_EQ(res.status, PlanStatus::kSolverFailure) << res.reason;
    EXPECT_TRUE(res.trajectory.empty());
  }
}

TEST(Planner, NoCorridorWhenTheGoalIsWalledIn) {
  const RobotConfig robot;
  MapSpec spec;
  // A wall across the whole map between start and goal.
  spec.boxes.push_back({Eigen::Vector3d(0.0, -3.6, -0.6), Eigen::Vector3d(0.3, 3.6, 3.1), 0.0});
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  PlanRequest r = s1Request();
  const PlanResult res = CoupledPlanner(robot, testConfig()).plan(r, *map);
  EXPECT_EQ(res.status, PlanStatus::kNoCorridor) << res.reason;
}

TEST(Planner, RandomWorldsProperties) {
  const RobotConfig robot;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uy(-3.0, 3.0), uz(0.5, 2.2), usize(0.3, 1.0), uyaw(-0.8, 0.8);
  int successes = 0, trials = 0;
  for (int world = 0; world < 12; ++world) {
    MapSpec spec;
    const int nb = 1 + world % 4;
    for (int b = 0; b < nb; ++b) {
      const Eigen::Vector3d c(ux(rng), uy(rng), 0.0);
      const Eigen::Vector3d h(usize(rng) / 2, usize(rng) / 2, 0.0);
      spec.boxes.push_back({Eigen::Vector3d(c.x() - h.x(), c.y() - h.y(), -0.6),
                            Eigen::Vector3d(c.x() + h.x(), c.y() + h.y(), 0.6 + usize(rng)), uyaw(rng)});
    }
    const auto map = am_mapping::OccupancyMap::fromSpec(spec);
    PlanRequest req;
    req.start.position = {ux(rng), uy(rng), uz(rng)};
    req.start.yaw = uyaw(rng);
    req.goal.position = {ux(rng), uy(rng), uz(rng)};
    if (world % 3 == 1) {
      req.goal.mode = DirectionMode::kFixed;
      const double yaw = req.start.yaw + 0.3 * uyaw(rng);
      req.goal.direction = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -0.3).normalized();
    }
    PlannerConfig cfg = testConfig();
    cfg.envelope = world % 4 == 3 ? Envelope::kSphere : Envelope::kPolyhedron;
    const PlanResult res = CoupledPlanner(robot, cfg).plan(req, *map);
    ++trials;
    // Every outcome is explicit; a success must be valid in every respect.
    EXPECT_FALSE(res.reason.empty());
    if (res.ok()) {
      ++successes;
      SCOPED_TRACE("world " + std::to_string(world));
      expectValidPlan(robot, cfg, req, res, spec.boxes);
      if (req.goal.mode == DirectionMode::kFixed) {
        const CoupledState e = res.trajectory.sample(robot, res.trajectory.duration());
        EXPECT_LT((e.ee_direction - req.goal.direction).norm(), 1e-6);
      }
    } else {
      EXPECT_TRUE(res.trajectory.empty());
      std::printf("world %d: %s: %s\n  start [%.17g, %.17g, %.17g] yaw %.17g goal [%.17g, %.17g, %.17g]\n", world,
                  toString(res.status), res.reason.c_str(), req.start.position.x(), req.start.position.y(),
                  req.start.position.z(), req.start.yaw, req.goal.position.x(), req.goal.position.y(),
                  req.goal.position.z());
      for (const auto& b : spec.boxes)
        std::printf("  box {min: [%.17g, %.17g, %.17g], max: [%.17g, %.17g, %.17g], yaw: %.17g}\n", b.min.x(), b.min.y(), b.min.z(), b.max.x(),
                    b.max.y(), b.max.z(), b.yaw);
    }
  }
  std::printf("random worlds: %d of %d planned\n", successes, trials);
  // Most random worlds are open enough to plan in; a planner failing them all is broken.
  EXPECT_GE(successes, trials / 2) << successes << " of " << trials;
}

TEST(Planner, PlanIsConstAndRepeatable) {
  const RobotConfig robot;
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  const CoupledPlanner planner(robot, testConfig());
  const PlanResult a = planner.plan(s1Request(), *map);
  const PlanResult b = planner.plan(s1Request(), *map);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_DOUBLE_EQ(a.stats.arrival_time_s, b.stats.arrival_time_s);
}

TEST(TrajectoryAudit, HullBoxSeparatingAxis) {
  BoxObstacle box{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 0.0};
  std::vector<Eigen::Vector3d> tet = {{1.5, 0.5, 0.5}, {2.5, 0.5, 0.5}, {2.0, 1.5, 0.5}, {2.0, 0.8, 1.5}};
  EXPECT_FALSE(hullIntersectsBox(tet, box));
  for (auto& p : tet) p.x() -= 0.6;  // one vertex now inside
  EXPECT_TRUE(hullIntersectsBox(tet, box));
  // An edge crossing the box with every vertex outside: only edge/face axes can tell.
  const std::vector<Eigen::Vector3d> seg = {{-1.0, 0.5, 0.5}, {2.0, 0.5, 0.5}, {0.5, -1.0, 3.0}};
  EXPECT_TRUE(hullIntersectsBox(seg, box));
  // Near a corner of a yawed box: apart unrotated-wise overlapping, separated once yawed.
  BoxObstacle yawed{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), M_PI / 4};
  const std::vector<Eigen::Vector3d> corner = {{1.05, 1.05, 0.5}, {1.3, 1.05, 0.5}, {1.05, 1.3, 0.5}, {1.1, 1.1, 0.9}};
  EXPECT_TRUE(hullIntersectsBox(corner, box) == false);
  EXPECT_FALSE(hullIntersectsBox(corner, yawed));
  const std::vector<Eigen::Vector3d> side = {{1.1, 0.5, 0.5}, {1.3, 0.5, 0.5}, {1.2, 0.6, 0.6}, {1.2, 0.4, 0.7}};
  EXPECT_FALSE(hullIntersectsBox(side, box));
  EXPECT_TRUE(hullIntersectsBox(side, yawed));  // the yawed box reaches x = 0.5 + 0.707
}

TEST(Planner, ConcurrentPlansOnOneMapAgree) {
  // The ROS nodelet plans from a worker thread: plan() is const and keeps no shared state.
  const RobotConfig robot;
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  const CoupledPlanner planner(robot, testConfig());
  PlanResult a, b;
  std::thread ta([&] { a = planner.plan(s1Request(), *map); });
  std::thread tb([&] { b = planner.plan(s1Request(), *map); });
  ta.join();
  tb.join();
  ASSERT_TRUE(a.ok() && b.ok()) << a.reason << " / " << b.reason;
  EXPECT_DOUBLE_EQ(a.stats.arrival_time_s, b.stats.arrival_time_s);
}

TEST(Planner, HigherPositionDegreeWorks) {
  // Degree 7 (minimum-snap-order spline, C^6) still penalises jerk and meets every property.
  const RobotConfig robot;
  PlannerConfig cfg = testConfig();
  cfg.position_degree = 7;
  cfg.yaw_degree = 5;
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  const PlanRequest req = s1Request();
  const PlanResult res = CoupledPlanner(robot, cfg).plan(req, *map);
  ASSERT_TRUE(res.ok()) << res.reason;
  EXPECT_EQ(res.trajectory.position.segments()[0].coeffs.cols(), 8);
  const TrajectoryAudit a = auditTrajectory(robot, cfg.limits, req, res.trajectory, spec.boxes, 1e-3);
  EXPECT_TRUE(a.limitsWithin(0.01));
  EXPECT_EQ(a.box_collisions, 0);
  EXPECT_LT(a.ee_position_error, 1e-6);
  PlannerConfig even = cfg;
  even.position_degree = 6;
  EXPECT_EQ(CoupledPlanner(robot, even).plan(req, *map).status, PlanStatus::kInvalidRequest);
}

namespace {
/// The reference state at t of a trajectory, as the planning nodelet hands it to a replan.
StartState stateAt(const RobotConfig& robot, const CoupledTrajectory& tr, double t) {
  return startStateFrom(tr.sample(robot, t));
}
}  // namespace

TEST(Planner, InFlightReplansToNearbyGoalsSucceed) {
  // Replans while flying S1: the start is the reference state (velocity, acceleration, yaw and
  // joint rates) at several instants of the first plan; the goals are S1's moved by up to
  // 10 cm (the ROS engineer's failing case: [1.6, 0, 1.1] from a moving start) or raised by
  // 15 cm (the planning nodelet test's replan at 40 % of the flight). Every replan
  // must succeed, pass the audit, and be quick.
  const RobotConfig robot;
  PlannerConfig cfg = testConfig();
  const MapSpec spec = wallWorld();
  const auto map = am_mapping::OccupancyMap::fromSpec(spec);
  const CoupledPlanner planner(robot, cfg);
  const PlanResult first = planner.plan(s1Request(), *map);
  ASSERT_TRUE(first.ok()) << first.reason;
  const double T = first.trajectory.duration();
  const std::vector<Eigen::Vector3d> goals = {{1.6, 0.0, 1.1}, {1.6, 0.0, 1.2}, {1.5, 0.0, 1.2}, {1.7, 0.0, 1.2},
                                              {1.6, 0.1, 1.2}, {1.6, -0.1, 1.15}, {1.6, 0.0, 1.3},
                                              {1.5, -0.1, 1.1}, {1.7, 0.1, 1.3},
                                              {1.6, 0.0, 1.35}};  // the planning nodelet test's replan
  int failures = 0, runs = 0;
  double worst_ms = 0.0;
  // 0.40-0.47: where the start hull touched a face of the first polyhedron on the side it was
  // moving to (no feasible continuation) before the corridor kept the hull's motion ahead.
  std::vector<double> times;
  for (double frac : {0.05, 0.15, 0.25, 0.35, 0.40, 0.42, 0.44, 0.47, 0.5, 0.65, 0.8, 0.9})
    times.push_back(frac * T + 0.4);  // now + 0.4 s, as the nodelet does
  for (double t : {4.25, 4.40, 4.45}) times.push_back(t);  // failed with 1.35 m before
  for (double t : times) {
    for (const auto& g : goals) {
      PlanRequest req;
      req.start = stateAt(robot, first.trajectory, t);
      req.goal.position = g;
      const PlanResult res = planner.plan(req, *map);
      ++runs;
      SCOPED_TRACE("t = " + std::to_string(t) + " goal [" + std::to_string(g.x()) + ", " + std::to_string(g.y()) + ", " +
                   std::to_string(g.z()) + "]");
      if (!res.ok()) {
        ++failures;
        std::printf("replan t=%.3f goal [%.2f %.2f %.2f] failed after %.0f ms: %s\n", t, g.x(), g.y(), g.z(),
                    res.stats.total_time_ms, res.reason.c_str());
        ADD_FAILURE() << res.reason;
        continue;
      }
      worst_ms = std::max(worst_ms, res.stats.total_time_ms);
      expectValidPlan(robot, cfg, req, res, spec.boxes);
    }
  }
  std::printf("in-flight replans: %d of %d succeeded, slowest %.1f ms\n", runs - failures, runs, worst_ms);
  EXPECT_EQ(failures, 0);
}
