// Commitment to observed free space and the receding-horizon loop (issue 18): the committed
// trajectory never leaves space the map has observed free, ends at rest within the limits,
// and joins the plan continuously; the loop commits, keeps, and fails a stalled goal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "am_planning/online/receding_horizon.h"
#include "am_planning/safety/commitment.h"
#include "test_trajectories.h"

using namespace am_planning;

namespace {

/// A map of [-2, 7] x [-3, 3] x [0, 3] at 0.1 m whose space x < x_free is observed free (rays
/// along +x from x = -1.95 that end beyond max range, so they clear free space only).
am_mapping::OccupancyMap observedUpTo(double x_free) {
  am_mapping::OccupancyMap map(Eigen::Vector3d(-2, -3, 0), Eigen::Vector3d(7, 3, 3), 0.1);
  am_mapping::CloudInsertConfig insert;
  insert.max_range = x_free + 0.1 + 1.95;  // a ray clears every cell it crosses but its last
  for (double y = -2.95; y < 3.0; y += 0.1)
    for (double z = 0.05; z < 3.0; z += 0.1) {
      const Eigen::Vector3d origin(-1.95, y, z);
      map.insertCloud({origin + Eigen::Vector3d(50.0, 0.0, 0.0)}, origin, insert);
    }
  return map;
}

/// The lowest x (m) of a cell not known free along the line y = 0, z = 1.5.
double unknownEdge(const am_mapping::OccupancyMap& map) {
  const auto blocked = map.blockedGrid();
  for (double x = -1.95; x < 7.0; x += 0.1)
    if (blocked->blockedAt(Eigen::Vector3d(x, 0.0, 1.5))) return std::round((x - 0.05) * 10.0) / 10.0;
  return 7.0;
}

double hullFront(const RobotConfig& robot, const CoupledState& s) {
  double x = -1e9;
  for (const auto& p : robotHullWorld(robot, s)) x = std::max(x, p.x());
  return x;
}

/// A planner and a receding horizon that never stop on the wall clock (reproducible on a
/// loaded machine), the horizon stalling after 3 s.
CoupledPlanner generousPlanner(const RobotConfig& robot) {
  PlannerConfig cfg;
  cfg.max_solve_time_s = 60.0;
  cfg.corridor.jps_time_limit_s = 10.0;
  return CoupledPlanner(robot, cfg);
}

/// A D435-class camera at the front of the body, level (config/sensor.yaml's camera).
SensorView forwardCamera() {
  SensorView v;
  v.T_B_S.translation() = Eigen::Vector3d(0.12, 0.0, 0.02);
  v.rectilinear = true;
  v.h_fov_rad = 87.0 * M_PI / 180.0;
  v.v_min_rad = -29.0 * M_PI / 180.0;
  v.v_max_rad = 29.0 * M_PI / 180.0;
  v.min_range_m = 0.3;
  v.max_range_m = 5.0;
  return v;
}

/// The first replan of goal `goal` from `start` with `config`.
OnlineStep firstReplan(const RobotConfig& robot, const RecedingHorizonConfig& config, const CoupledPlanner& planner,
                       const EeGoal& goal, const StartState& start, const am_mapping::OccupancyMap& map) {
  RecedingHorizon online(robot, config);
  online.start(1, goal, 0.0);
  return online.replan(planner, start, 0.25, map);
}

RecedingHorizonConfig generousHorizon() {
  RecedingHorizonConfig config;
  config.stall_timeout_s = 3.0;
  config.max_solve_time_s = config.rest_max_solve_time_s = 60.0;
  return config;
}

}  // namespace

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

TEST(Commitment, ConfigRefusesBadValues) {
  CommitConfig c;
  EXPECT_EQ(c.validate(), "");
  c.dt_s = 0.0;
  EXPECT_NE(c.validate().find("dt_s"), std::string::npos);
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

TEST(RecedingHorizon, LookTrajectoryTurnsInPlaceRestToRestWithinTheYawRate) {
  const RobotConfig robot;
  StartState start;
  start.position = Eigen::Vector3d(1.0, 2.0, 1.5);
  start.yaw = 0.3;
  // A long turn holds the rate between two ramps: |turn| / rate + the ramp time (a quintic
  // would take 1.875 |turn| / rate); a small one is a quintic of at least 0.2 s.
  for (const double to : {-1.2, 2.9, 0.35, 0.38}) {
    const CoupledTrajectory look = lookTrajectory(start, to, 0.1);
    const double T = look.duration(), turn = std::abs(to - start.yaw);
    if (turn > 0.2)
      EXPECT_NEAR(T, turn / 0.1 + kLookRampS, 0.01 * turn) << "to " << to;
    else
      EXPECT_NEAR(T, std::max(0.2, 1.875 * turn / 0.1), 0.01) << "to " << to;
    double peak = 0.0, jump = 0.0, last_yaw = start.yaw, last_rate = 0.0;
    for (double t = 0.0; t <= T; t += 0.005) {
      const CoupledState s = look.sample(robot, t);
      EXPECT_LT((s.position - start.position).norm(), 1e-12);
      EXPECT_LT(s.velocity.norm(), 1e-12);
      EXPECT_LT((s.joints - start.joints).norm(), 1e-12);
      peak = std::max(peak, std::abs(s.yaw_rate));
      // Continuous yaw and rate (no step at the joins of the ramps).
      jump = std::max({jump, std::abs(s.yaw - last_yaw) - 0.1 * 0.005, std::abs(s.yaw_rate - last_rate) - 0.4 * 0.005});
      last_yaw = s.yaw;
      last_rate = s.yaw_rate;
      // rad/s^2: 1.5 rate / ramp for a long turn; 5.8 turn / T^2 for a small quintic
      EXPECT_LE(std::abs(look.yaw.evaluate(t, 2)(0)), turn > 0.2 ? 1.5 * 0.1 / kLookRampS + 1e-3 : 5.78 * turn / (T * T))
          << "t " << t;
    }
    EXPECT_LE(peak, 0.1 + 1e-9) << "to " << to;
    if (turn > 0.2) {
      EXPECT_GT(peak, 0.099) << "to " << to;
    }
    EXPECT_LE(jump, 1e-9) << "to " << to;
    const CoupledState end = look.sample(robot, T);
    EXPECT_NEAR(end.yaw, to, 1e-9);
    EXPECT_NEAR(end.yaw_rate, 0.0, 1e-9);
    EXPECT_NEAR(look.yaw.evaluate(0.0, 2)(0), 0.0, 1e-12);
    EXPECT_NEAR(look.yaw.evaluate(T, 2)(0), 0.0, 1e-9);
  }
  // Any number of joints is held.
  start.joints = jointVector({0.1, 0.2, 0.3});
  const CoupledTrajectory look3 = lookTrajectory(start, 1.3, 0.1);
  EXPECT_EQ(look3.joints.dimension(), 3);
  EXPECT_LT((look3.joints.evaluate(0.5 * look3.duration()) - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-12);
}

TEST(RecedingHorizon, WithAForwardSensorAtRestItTurnsToFaceUnseenSpaceItsPlanHeadsFor) {
  // Observed up to x = 2, the robot at rest facing +y and the goal far along +x: the plan can
  // move the robot towards x = 2, where it would stop with that edge beside it, unseen by a
  // forward camera. With the camera's view it turns to face the edge first; with a sensor that
  // sees all round (the default) it moves.
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  EeGoal goal;
  goal.position = Eigen::Vector3d(5.0, 0.0, 1.2);
  StartState start;
  start.position = Eigen::Vector3d(0.0, 0.0, 1.5);
  start.yaw = M_PI / 2;
  RecedingHorizonConfig all_round = generousHorizon();
  const OnlineStep moves = firstReplan(robot, all_round, planner, goal, start, map);
  ASSERT_TRUE(moves.commit) << moves.reason;
  EXPECT_FALSE(moves.look) << moves.reason;
  const CoupledTrajectory& m = moves.commitment.trajectory;
  EXPECT_GT((m.position.evaluate(m.duration()) - start.position).norm(), 0.3);
  RecedingHorizonConfig camera = all_round;
  camera.view = forwardCamera();
  const OnlineStep turns = firstReplan(robot, camera, planner, goal, start, map);
  ASSERT_TRUE(turns.commit) << turns.reason;
  ASSERT_TRUE(turns.look) << turns.reason;
  const CoupledTrajectory& look = turns.commitment.trajectory;
  EXPECT_LT(look.sample(robot, look.duration()).yaw, M_PI / 2 - 0.5);  // towards +x
  EXPECT_LT((look.position.evaluate(look.duration()) - start.position).norm(), 1e-9);
  EXPECT_FALSE(firstBlockedContact(robot, look, 0.0, look.duration(), *map.blockedGrid(), 0.01, 0.0).collides);
  // Facing the edge, the same camera moves.
  StartState facing = start;
  facing.yaw = 0.0;
  const OnlineStep forward = firstReplan(robot, camera, planner, goal, facing, map);
  ASSERT_TRUE(forward.commit) << forward.reason;
  EXPECT_FALSE(forward.look) << forward.reason;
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

TEST(SensorView, ACameraSeesAheadWithinItsFieldAndALidarAllRoundWithinItsBeams) {
  const SensorView camera = forwardCamera();
  const Eigen::Vector3d at(1.0, 2.0, 1.5);
  EXPECT_TRUE(SensorView().allRound());
  EXPECT_FALSE(camera.allRound());
  EXPECT_TRUE(camera.sees(at + Eigen::Vector3d(2.0, 0.0, 0.0), at, 0.0));
  EXPECT_TRUE(camera.sees(at + Eigen::Vector3d(2.0, 1.7, 0.0), at, 0.0));    // 40 deg left
  EXPECT_FALSE(camera.sees(at + Eigen::Vector3d(2.0, 2.2, 0.0), at, 0.0));   // 48 deg left
  EXPECT_FALSE(camera.sees(at + Eigen::Vector3d(1.0, 0.0, -0.7), at, 0.0));  // 35 deg below
  EXPECT_FALSE(camera.sees(at + Eigen::Vector3d(-2.0, 0.0, 0.0), at, 0.0));  // behind
  EXPECT_FALSE(camera.sees(at + Eigen::Vector3d(0.3, 0.0, 0.0), at, 0.0));   // nearer than 0.3 m
  EXPECT_FALSE(camera.sees(at + Eigen::Vector3d(5.5, 0.0, 0.0), at, 0.0));   // beyond 5 m
  EXPECT_TRUE(camera.sees(at + Eigen::Vector3d(0.0, 2.0, 0.0), at, M_PI / 2));  // yawed to face +y
  // A lidar tilted 0.5 rad forward (sensor.yaml): beams -7..52 deg in its frame, so ahead it sees
  // 30 deg below the horizon, behind it nothing below 20 deg above it.
  SensorView lidar;
  lidar.T_B_S.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  lidar.v_min_rad = -7.0 * M_PI / 180.0;
  lidar.v_max_rad = 52.0 * M_PI / 180.0;
  lidar.max_range_m = 10.0;
  const Eigen::Vector3d below(std::cos(0.52), 0.0, -std::sin(0.52));
  EXPECT_TRUE(lidar.sees(at + 2.0 * below, at, 0.0));
  EXPECT_FALSE(lidar.sees(at + 2.0 * Eigen::Vector3d(-below.x(), 0.0, below.z()), at, 0.0));
  EXPECT_TRUE(lidar.sees(at + 2.0 * Eigen::Vector3d(-below.x(), 0.0, below.z()), at, M_PI));  // turned round
  EXPECT_TRUE(lidar.sees(at + Eigen::Vector3d(0.0, 3.0, 0.5), at, 0.0));  // beside, above the horizon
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
}

TEST(RecedingHorizon, AtRestBlockedByUnseenSpaceItTurnsToLookInObservedFreeSpace) {
  // Facing +y at rest near the edge of what was observed, the goal far along +x: where the
  // plan cannot move the robot, it turns in place to face the unknown cell the plan meets.
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const RecedingHorizonConfig config = generousHorizon();
  EeGoal goal;
  goal.position = Eigen::Vector3d(5.0, 0.0, 1.2);
  int looks = 0;
  for (double x = 0.8; x < 1.95; x += 0.1) {
    RecedingHorizon online(robot, config);
    online.start(1, goal, 0.0);
    StartState start;
    start.position = Eigen::Vector3d(x, 0.0, 1.5);
    start.yaw = M_PI / 2;
    const OnlineStep step = online.replan(planner, start, 0.25, map);
    if (!step.look) continue;
    ++looks;
    ASSERT_TRUE(step.commit);
    EXPECT_FALSE(step.commitment.whole_plan);
    EXPECT_NE(step.reason.find("turning"), std::string::npos) << step.reason;
    const CoupledTrajectory& look = step.commitment.trajectory;
    const CoupledState end = look.sample(robot, look.duration());
    const Eigen::Vector3d d = step.commitment.contact_cell - start.position;
    const double bearing = std::atan2(d.y(), d.x());
    EXPECT_LT(std::abs(std::remainder(end.yaw - bearing, 2 * M_PI)), 0.5 * std::abs(bearing - M_PI / 2) + 1e-6);
    EXPECT_LT((end.position - start.position).norm(), 1e-9);
    // Its whole swept hull is observed free.
    const MapCollision hit = firstBlockedContact(robot, look, 0.0, look.duration(), *map.blockedGrid(), 0.01, 0.0);
    EXPECT_FALSE(hit.collides) << "x " << x;
    online.accept(step);
    std::string why;
    // Turning is progress until the turn ends; a second replan meanwhile keeps the turn.
    EXPECT_EQ(online.check(0.25 + look.duration() + 2.9, &why), OnlineOutcome::kActive) << why;
    const OnlineStep during = online.replan(planner, start, 1.25, map);
    EXPECT_FALSE(during.look);  // the turn flown now is kept, not restarted
    // Nor is a turn wandering: the approach clock stops while it is flown (a half turn at the
    // paper's 0.1 rad/s takes about 59 s, longer than approach_timeout_s).
    RecedingHorizonConfig patient = config;
    patient.stall_timeout_s = 1e3;
    RecedingHorizon slow(robot, patient);
    slow.start(1, goal, 0.0);
    slow.accept(step);
    const double approach_end = patient.approach_timeout_s + look.duration();
    EXPECT_EQ(slow.check(approach_end - 0.1, &why), OnlineOutcome::kActive) << why;
    EXPECT_EQ(slow.check(approach_end + 0.1, &why), OnlineOutcome::kNoProgress);
  }
  EXPECT_GT(looks, 0);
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
