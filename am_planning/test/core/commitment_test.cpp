// Commitment to observed free space and the receding-horizon loop (issue 18): the committed
// trajectory never leaves space the map has observed free, ends at rest within the limits,
// and joins the plan continuously; the loop commits, keeps, and fails a stalled goal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "am_planning/online/receding_horizon.h"
#include "am_planning/safety/commitment.h"
#include "online_fixtures.h"
#include "test_trajectories.h"

using namespace am_planning;

using namespace am_planning::test_online;

TEST(Commitment, BlockedGridHoldsEveryCellNotObservedFree) {
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const auto blocked = map.blockedGrid();
  EXPECT_FALSE(blocked->blockedAt(Eigen::Vector3d(1.0, 0.0, 1.5)));
  EXPECT_FALSE(blocked->blockedAt(Eigen::Vector3d(1.95, 2.95, 0.05)));
  EXPECT_TRUE(blocked->blockedAt(Eigen::Vector3d(2.15, 0.0, 1.5)));  // never observed
  EXPECT_TRUE(blocked->blockedAt(Eigen::Vector3d(6.0, 0.0, 1.5)));
  EXPECT_TRUE(blocked->blockedAt(Eigen::Vector3d(-5.0, 0.0, 1.5)));  // outside the bounds
  // The planner's own view of the same map: unknown space is free.
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(6.0, 0.0, 1.5)));
}

TEST(Commitment, CommitsOnlyWhatEndsAtRestInObservedFreeSpace) {
  const RobotConfig robot;
  const DynamicLimits limits;
  const am_mapping::OccupancyMap map = observedUpTo(2.5);
  const CoupledTrajectory plan = moveX(Eigen::Vector3d(-1.0, 0.0, 1.5), 5.0, 7.0);  // to x = 4
  const CommitConfig config;
  const Commitment c = commitToKnownFree(robot, plan, *map.blockedGrid(), limits, config);
  ASSERT_TRUE(c.ok) << c.reason;
  const double edge = unknownEdge(map);
  EXPECT_NEAR(edge, 2.5, 0.1 + 1e-9);
  EXPECT_FALSE(c.whole_plan);
  EXPECT_GT(c.t_commit, 0.5);
  EXPECT_LT(c.t_commit, c.t_first_contact);
  EXPECT_GE(hullFront(robot, plan.sample(robot, c.t_first_contact)), edge - config.margin_m - 1e-9);
  // The committed trajectory: the plan up to t_commit, exactly, then a stop to rest.
  const CoupledTrajectory& k = c.trajectory;
  EXPECT_NEAR(k.duration(), c.t_commit + c.tail_s, 1e-9);
  for (double t : {0.0, 0.5 * c.t_commit, c.t_commit - 1e-6}) {
    EXPECT_LT((k.sample(robot, t).position - plan.sample(robot, t).position).norm(), 1e-9);
  }
  const CoupledState before = k.sample(robot, c.t_commit - 1e-7), after = k.sample(robot, c.t_commit + 1e-7);
  EXPECT_LT((before.position - after.position).norm(), 1e-6);
  EXPECT_LT((before.velocity - after.velocity).norm(), 1e-5);
  EXPECT_LT((before.acceleration - after.acceleration).norm(), 1e-4);
  const CoupledState end = k.sample(robot, k.duration());
  EXPECT_LT(end.velocity.norm(), 1e-9);
  EXPECT_LT(end.acceleration.norm(), 1e-9);
  // Its whole swept hull stays in observed free space, and within the limits.
  EXPECT_FALSE(firstBlockedContact(robot, k, 0.0, k.duration(), *map.blockedGrid(), 0.005, 0.0).collides);
  for (double t = 0.0; t <= k.duration(); t += 0.01) {
    const CoupledState s = k.sample(robot, t);
    EXPECT_LE(hullFront(robot, s), edge + 1e-9);
    EXPECT_LE(s.velocity.cwiseAbs().maxCoeff(), limits.v_max.maxCoeff() + 1e-6);
    EXPECT_LE(s.acceleration.cwiseAbs().maxCoeff(), limits.a_max.maxCoeff() + 1e-6);
  }
  // The commit is the latest one that can stop in time: one step later the stop would not fit.
  const double later = std::min(c.t_commit + config.step_s, c.t_first_contact - config.dt_s);
  if (later > c.t_commit + 1e-9) {
    const CoupledTrajectory tail = brakingTrajectory(plan.sample(robot, later), limits);
    EXPECT_TRUE(firstBlockedContact(robot, tail, 0.0, tail.duration(), *map.blockedGrid(), config.dt_s,
                                    config.margin_m)
                    .collides);
  }
}

TEST(Commitment, TheWholePlanWhenItIsObservedFreeAndNothingWhenEvenStoppingIsNot) {
  const RobotConfig robot;
  const am_mapping::OccupancyMap map = observedUpTo(6.9);
  const CoupledTrajectory plan = moveX(Eigen::Vector3d(-1.0, 0.0, 1.5), 5.0, 7.0);
  const Commitment whole = commitToKnownFree(robot, plan, *map.blockedGrid(), DynamicLimits(), CommitConfig());
  ASSERT_TRUE(whole.ok);
  EXPECT_TRUE(whole.whole_plan);
  EXPECT_NEAR(whole.trajectory.duration(), plan.duration(), 1e-12);
  const am_mapping::OccupancyMap unseen(Eigen::Vector3d(-2, -3, 0), Eigen::Vector3d(7, 3, 3), 0.1);
  const Commitment none = commitToKnownFree(robot, plan, *unseen.blockedGrid(), DynamicLimits(), CommitConfig());
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("even stopping at once"), std::string::npos) << none.reason;
}

TEST(Commitment, TheMapBoundsAreAGeofenceThatTheMarginDoesNotGrow) {
  // Flown 4 cm above the floor of the bounds in space observed free: the margin grows cells
  // not known free (they may hide a surface), not the geofence, so this commits whole; 4 cm
  // below it does not commit at all.
  const RobotConfig robot;
  const am_mapping::OccupancyMap map = observedUpTo(6.9);
  CommitConfig config;
  config.margin_m = 0.1;
  for (const double above : {0.04, -0.04}) {
    CoupledTrajectory plan = moveX(Eigen::Vector3d(-1.0, 0.0, 1.5), 5.0, 7.0);
    double lowest = 1e9;
    for (const auto& p : robotHullWorld(robot, plan.sample(robot, 0.0))) lowest = std::min(lowest, p.z());
    plan = moveX(Eigen::Vector3d(-1.0, 0.0, 1.5 - lowest + above), 5.0, 7.0);
    const Commitment c = commitToKnownFree(robot, plan, *map.blockedGrid(), DynamicLimits(), config);
    EXPECT_EQ(c.whole_plan, above > 0.0) << above << ": " << c.reason;
    EXPECT_EQ(c.ok, above > 0.0) << above << ": " << c.reason;
  }
}

TEST(Commitment, AStartNearerThanTheMarginEscapesOnlyByMovingAwayWithinTheEscapeTime) {
  // At rest with the hull's front 5 cm from unknown space (x >= 2), within the 0.1 m margin:
  // without an escape nothing commits; with one, a move back commits whole (its samples keep
  // the start's 5 cm less a quarter of the margin until they keep the margin), a move along the
  // edge or into it does not.
  const RobotConfig robot;
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const DynamicLimits limits;
  StartState start;
  start.position = Eigen::Vector3d(0.0, 0.0, 1.5);
  start.position.x() += unknownEdge(map) - 0.05 - hullFront(robot, moveToLookTrajectory(start, start.position, 0.0, limits).sample(robot, 0.0));
  CommitConfig config;
  config.margin_m = 0.1;
  auto commit = [&](const Eigen::Vector3d& delta) {
    return commitToKnownFree(robot, moveToLookTrajectory(start, start.position + delta, 0.0, limits),
                             *map.blockedGrid(), limits, config);
  };
  const Eigen::Vector3d back(-1.0, 0.0, 0.0), along(0.0, 1.5, 0.0), into(0.3, 0.0, 0.0);
  EXPECT_FALSE(commit(back).ok) << commit(back).reason;
  config.escape_s = 2.0;
  const Commitment away = commit(back);
  ASSERT_TRUE(away.whole_plan) << away.reason;
  EXPECT_NE(away.reason.find("leave a start 0.025 m"), std::string::npos) << away.reason;
  const CoupledTrajectory& t = away.trajectory;
  EXPECT_FALSE(firstBlockedContact(robot, t, 0.0, t.duration(), *map.blockedGrid(), 0.005, 0.01).collides);
  EXPECT_FALSE(commit(along).ok) << commit(along).reason;
  EXPECT_FALSE(commit(into).ok) << commit(into).reason;
  // Nearer than two quarters of the margin: no escape.
  start.position.x() += 0.03;
  EXPECT_FALSE(commit(back).ok) << commit(back).reason;
}

TEST(Commitment, ConfigRefusesBadValues) {
  CommitConfig c;
  EXPECT_EQ(c.validate(), "");
  c.dt_s = 0.0;
  EXPECT_NE(c.validate().find("dt_s"), std::string::npos);
  c = CommitConfig();
  c.escape_s = -1.0;
  EXPECT_NE(c.validate().find("escape_s"), std::string::npos);
  RecedingHorizonConfig r;
  EXPECT_EQ(r.validate(), "");
  r.replan_period_s = 0.5;  // slower than 5 Hz
  EXPECT_NE(r.validate().find("replan_period_s"), std::string::npos);
  RecedingHorizonConfig impatient_at_rest;
  impatient_at_rest.rest_max_solve_time_s = 0.5 * impatient_at_rest.max_solve_time_s;
  EXPECT_NE(impatient_at_rest.validate().find("rest_max_solve_time_s"), std::string::npos);
}

TEST(RecedingHorizon, CommitsTowardsTheGoalAndFailsWhenStalled) {
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const RecedingHorizonConfig config = generousHorizon();
  RecedingHorizon online(robot, config);
  EeGoal goal;
  goal.position = Eigen::Vector3d(5.0, 0.0, 1.2);
  online.start(7, goal, 0.0);
  StartState start;
  start.position = Eigen::Vector3d(-0.5, 0.0, 1.5);
  const OnlineStep step = online.replan(planner, start, 0.25, map);
  ASSERT_TRUE(step.plan.ok()) << step.plan.reason;
  ASSERT_TRUE(step.commit) << step.reason;
  const CoupledState end = step.plan.trajectory.sample(robot, step.plan.trajectory.duration());
  ASSERT_GT(end.ee_position.x(), 4.9) << "T " << step.plan.trajectory.duration();
  EXPECT_EQ(step.outcome, OnlineOutcome::kActive);
  EXPECT_EQ(step.map_revision, map.revision());
  EXPECT_FALSE(step.commitment.whole_plan);
  EXPECT_GT(online.leadTime(), 0.0);
  online.accept(step);
  EXPECT_NEAR(online.committedStart(), 0.25, 1e-12);
  const double stop_time = 0.25 + online.committed().duration();
  std::string why;
  EXPECT_EQ(online.check(stop_time + 2.9, &why), OnlineOutcome::kActive);
  // The same stop again is no progress: the goal fails stall_timeout after the robot stopped.
  OnlineStep again = step;
  again.t0 = stop_time;
  online.accept(again);
  EXPECT_EQ(online.check(stop_time + 3.1, &why), OnlineOutcome::kNoProgress);
  EXPECT_NE(why.find("no committed progress"), std::string::npos) << why;
  // Moving without coming nearer the goal (a wander) ends too, after approach_timeout_s.
  RecedingHorizonConfig wander = config;
  wander.stall_timeout_s = 1000.0;
  wander.approach_timeout_s = 5.0;
  RecedingHorizon other(robot, wander);
  other.start(8, goal, 0.0);
  other.accept(step);
  EXPECT_EQ(other.check(5.2, &why), OnlineOutcome::kActive);
  EXPECT_EQ(other.check(5.3, &why), OnlineOutcome::kNoProgress);
  EXPECT_NE(why.find("nearer the goal"), std::string::npos) << why;
}

TEST(RecedingHorizon, AGoalInsideAnObstacleSeenFailsAfterTheConfirmations) {
  const RobotConfig robot;
  PlannerConfig cfg;
  cfg.max_solve_time_s = 60.0;
  const CoupledPlanner planner(robot, cfg);
  am_mapping::OccupancyMap map = observedUpTo(2.0);
  am_mapping::BoxObstacle box;
  box.min = Eigen::Vector3d(3.5, -1.0, 0.0);
  box.max = Eigen::Vector3d(4.5, 1.0, 2.5);
  map.addBox(box);
  RecedingHorizonConfig config;
  config.max_solve_time_s = 60.0;
  RecedingHorizon online(robot, config);
  EeGoal goal;
  goal.position = Eigen::Vector3d(4.0, 0.0, 1.2);
  online.start(3, goal, 0.0);
  StartState start;
  start.position = Eigen::Vector3d(-0.5, 0.0, 1.5);
  const OnlineStep first = online.replan(planner, start, 0.25, map);
  EXPECT_EQ(first.plan.status, PlanStatus::kGoalInCollision);
  EXPECT_EQ(first.outcome, OnlineOutcome::kActive);  // one finding is not yet enough
  EXPECT_FALSE(first.commit);
  const OnlineStep second = online.replan(planner, start, 0.5, map);
  EXPECT_EQ(second.outcome, OnlineOutcome::kGoalOccupied);
}

TEST(RecedingHorizon, AFailedReplanKeepsTheRouteFlownAndCommitsFurtherOnTheGrownMap) {
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  PlannerConfig hopeless_cfg = planner.config();
  hopeless_cfg.max_iterations = 1;  // every solve ends at its iteration limit
  const CoupledPlanner hopeless(robot, hopeless_cfg);
  const RecedingHorizonConfig config = generousHorizon();
  EeGoal goal;
  goal.position = Eigen::Vector3d(5.0, 0.0, 1.2);
  StartState rest;
  rest.position = Eigen::Vector3d(-0.5, 0.0, 1.5);
  const am_mapping::OccupancyMap seen = observedUpTo(2.0), grown = observedUpTo(3.0);
  am_mapping::OccupancyMap blocked_route = observedUpTo(3.0);
  am_mapping::BoxObstacle box;  // across the route, in the newly seen part
  box.min = Eigen::Vector3d(2.4, -3.0, 0.0);
  box.max = Eigen::Vector3d(2.6, 3.0, 3.0);
  blocked_route.addBox(box);
  for (const int variant : {0, 1, 2}) {  // 0: kept; 1: the route is now blocked; 2: keeping is off
    RecedingHorizonConfig c = config;
    c.keep_route_m = variant == 2 ? -1.0 : 0.3;
    RecedingHorizon online(robot, c);
    online.start(5, goal, 0.0);
    const OnlineStep first = online.replan(planner, rest, 0.25, seen);
    ASSERT_TRUE(first.commit) << first.reason;
    online.accept(first);
    const double t = 0.5;
    ASSERT_LT(t, first.commitment.t_commit);
    const StartState on_route = startStateFrom(online.committed().sample(robot, t));
    const am_mapping::OccupancyMap& map = variant == 1 ? blocked_route : grown;
    const OnlineStep second = online.replan(hopeless, on_route, 0.25 + t, map);
    ASSERT_FALSE(second.plan.ok());
    EXPECT_EQ(second.kept_route, variant == 0) << second.reason;
    EXPECT_EQ(second.commit, variant == 0) << second.reason;
    if (variant != 0) continue;
    EXPECT_NE(second.reason.find("kept the route"), std::string::npos) << second.reason;
    // It continues the route from the replan's start, commits further than before on the
    // grown map, and its swept hull is known free there.
    const CoupledTrajectory& kept = second.commitment.trajectory;
    EXPECT_LT((kept.position.evaluate(0.0) - on_route.position).norm(), 1e-6);
    EXPECT_GT(second.commitment.t_commit + t, first.commitment.t_commit + 0.1);
    EXPECT_FALSE(firstBlockedContact(robot, kept, 0.0, kept.duration(), *map.blockedGrid(), 0.01, 0.0).collides);
    online.accept(second);
    EXPECT_NEAR(online.committedStart(), 0.25 + t, 1e-12);
  }
}

TEST(RecedingHorizon, ACommitWhoseStopIsAtTheGoalWithinTheToleranceEndsTheReplans) {
  // Observed up to x = 2, the end-effector goal just at that edge: the last centimetres of the
  // plan meet unknown space, so only a stop short of the goal commits; a stop within
  // arrive_tolerance_m of it is committed to the goal, one farther is not.
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  int arrived = 0, short_of = 0;
  for (double gx = 2.0; gx < 2.2; gx += 0.01) {
    EeGoal goal;
    goal.position = Eigen::Vector3d(gx, 0.0, 1.2);
    for (const double tolerance : {0.0, 0.05}) {
      RecedingHorizonConfig config = generousHorizon();
      config.arrive_tolerance_m = tolerance;
      RecedingHorizon online(robot, config);
      online.start(1, goal, 0.0);
      StartState start;
      start.position = Eigen::Vector3d(0.0, 0.0, 1.5);
      const OnlineStep step = online.replan(planner, start, 0.25, map);
      if (!step.commit || step.commitment.whole_plan) continue;
      const CoupledTrajectory& c = step.commitment.trajectory;
      const double miss = (c.sample(robot, c.duration()).ee_position - goal.position).norm();
      if (tolerance > 0.0 && miss <= tolerance) {
        ++arrived;
        EXPECT_EQ(step.outcome, OnlineOutcome::kCommittedToGoal) << step.reason;
        EXPECT_NE(step.reason.find("arrive_tolerance"), std::string::npos) << step.reason;
      } else {
        ++short_of;
        EXPECT_EQ(step.outcome, OnlineOutcome::kActive) << "goal x " << gx << " miss " << miss;
      }
    }
  }
  EXPECT_GT(arrived, 0);
  EXPECT_GT(short_of, 0);
}

TEST(RecedingHorizon, ConfigRefusesABadViewOrArrivalTolerance) {
  RecedingHorizonConfig c;
  EXPECT_EQ(c.validate(), "");
  c.view.h_fov_rad = 0.0;
  EXPECT_NE(c.validate().find("view h_fov_rad"), std::string::npos);
  c = RecedingHorizonConfig();
  c.view.v_min_rad = 2.0;  // above v_max_rad (and the pole)
  EXPECT_NE(c.validate().find("v_min_rad"), std::string::npos);
  c = RecedingHorizonConfig();
  c.view.h_fov_rad = 0.5;  // the margin (0.17) must be less than a quarter of the view
  EXPECT_NE(c.validate().find("look_view_margin_rad"), std::string::npos);
  c = RecedingHorizonConfig();
  c.arrive_tolerance_m = std::nan("");
  EXPECT_NE(c.validate().find("arrive_tolerance_m"), std::string::npos);
  c = RecedingHorizonConfig();
  c.arrive_direction_tol_rad = -0.1;
  EXPECT_NE(c.validate().find("arrive_direction_tol_rad"), std::string::npos);
  for (const double bad : {-0.1, 3.5, std::nan("")}) {
    c = RecedingHorizonConfig();
    c.look_back_max_m = bad;
    EXPECT_NE(c.validate().find("look_back_max_m"), std::string::npos) << bad;
  }
}

TEST(RecedingHorizon, APlanGrazingAnObstacleSeenIsPlannedAgainWithTheMargin) {
  // Everything observed, a box seen beside the straight route: the plan keeps only the
  // planner's margin to it, so the commitment (commit.margin_m from every occupied cell) cuts it
  // there; with plan_margin_m the replan plans again clear of it and commits to the goal. (The
  // start keeps clear of the plane of the box's face: a corridor face lies on it.)
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  am_mapping::OccupancyMap map = observedUpTo(6.9);
  am_mapping::BoxObstacle box;
  box.min = Eigen::Vector3d(1.8, 0.36, 0.0);
  box.max = Eigen::Vector3d(4.8, 3.0, 3.0);
  map.addBox(box);
  EeGoal goal;
  goal.position = Eigen::Vector3d(4.5, 0.0, 1.2);
  StartState rest;
  rest.position = Eigen::Vector3d(-0.5, -0.3, 1.5);
  for (const double plan_margin : {0.0, 0.11}) {
    RecedingHorizonConfig config = generousHorizon();
    config.commit.margin_m = 0.1;
    config.plan_margin_m = plan_margin;
    RecedingHorizon online(robot, config);
    online.start(7, goal, 0.0);
    const OnlineStep step = online.replan(planner, rest, 0.25, map);
    ASSERT_TRUE(step.plan.ok()) << step.reason;
    if (plan_margin == 0.0) {
      ASSERT_FALSE(step.commitment.whole_plan) << "the scene no longer grazes the box: " << step.reason;
      EXPECT_TRUE(map.isOccupied(step.commitment.contact_cell)) << step.reason;
      continue;
    }
    EXPECT_TRUE(step.commitment.whole_plan) << step.reason;
    EXPECT_EQ(step.outcome, OnlineOutcome::kCommittedToGoal) << step.reason;
    EXPECT_NE(step.reason.find("planned again with margin"), std::string::npos) << step.reason;
    const CoupledTrajectory& c = step.commitment.trajectory;
    EXPECT_FALSE(firstBlockedContact(robot, c, 0.0, c.duration(), *map.blockedGrid(), 0.01, 0.1).collides);
  }
}

TEST(RecedingHorizon, ConfigRefusesABadPlanMargin) {
  RecedingHorizonConfig config;
  config.plan_margin_m = -0.1;
  EXPECT_NE(config.validate().find("plan_margin_m"), std::string::npos);
  config.plan_margin_m = 0.6;
  EXPECT_NE(config.validate().find("plan_margin_m"), std::string::npos);
  config.plan_margin_m = 0.11;
  EXPECT_EQ(config.validate(), "");
}

TEST(Commitment, TheGridSweepFindsTheContactsOfThePredicateSweep) {
  // firstGridContact reads the cells; firstContact asks a predicate: the same first contact
  // (time and cell), the cells beyond the grid blocked and not grown.
  const RobotConfig robot;
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const am_mapping::VoxelGrid& grid = *map.blockedGrid();
  StartState start;
  start.position = Eigen::Vector3d(0.0, 0.0, 1.5);
  int hits = 0, clear = 0;
  for (const Eigen::Vector3d& to : {Eigen::Vector3d(3.0, 0.5, 1.2), Eigen::Vector3d(-1.0, -2.9, 1.0),
                                   Eigen::Vector3d(1.0, 0.0, 2.6), Eigen::Vector3d(1.5, 1.0, 1.5)}) {
    const CoupledTrajectory move = moveToLookTrajectory(start, to, 0.4, DynamicLimits{});
    for (const double margin : {0.0, 0.1}) {
      const MapCollision a = firstGridContact(robot, move, 0.0, move.duration(), grid, 0.02, margin);
      const MapCollision b = firstContact(
          robot, move, 0.0, move.duration(), grid.resolution, [&grid](const Eigen::Vector3d& c) { return grid.blockedAt(c); },
          0.02, margin, [&grid](const Eigen::Vector3d& c) { return !grid.inside(grid.cellAt(c)); });
      ASSERT_EQ(a.collides, b.collides) << to.transpose() << " margin " << margin;
      EXPECT_EQ(a.t, b.t);
      EXPECT_LT((a.voxel - b.voxel).norm(), 1e-12);
      (a.collides ? hits : clear) += 1;
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(clear, 0);
}

TEST(RecedingHorizon, APlanThatFailedWaitsBeforeItIsTriedAgainLongerEachTime) {
  // RetryBackoff (the margin plan, the plans on the grown map and with unknown space near the
  // start occupied): 0.4 s after a failure, doubling up to 3.2 s; one that helps resets it.
  RetryBackoff retry;
  EXPECT_TRUE(retry.ready(0.0));
  retry.failed(1.0);
  EXPECT_FALSE(retry.ready(1.39));
  EXPECT_TRUE(retry.ready(1.4));
  double t = 1.4;
  for (const double wait : {0.8, 1.6, 3.2, 3.2}) {
    retry.failed(t);
    EXPECT_FALSE(retry.ready(t + wait - 0.01)) << "wait " << wait;
    EXPECT_TRUE(retry.ready(t + wait)) << "wait " << wait;
    t += wait;
  }
  retry.helped();
  retry.failed(t);
  EXPECT_TRUE(retry.ready(t + 0.4));
  EXPECT_FALSE(retry.ready(t + 0.39));
  retry.reset();
  EXPECT_TRUE(retry.ready(t));
}
