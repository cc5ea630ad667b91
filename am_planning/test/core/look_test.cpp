// Looking before moving into unseen space (issue 18): turns in place and moves to look where a
// forward sensor cannot see, the sensor's view, and the trajectories they fly.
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

TEST(RecedingHorizon, WhenNoTurnShowsTheUnseenCellBelowItMovesToWhereTheCameraSeesIt) {
  // Observed up to x = 2, the goal low beyond it: the plan first meets unknown space at the
  // edge, low, where the arm goes (the camera's view ends 29 deg below level); no yaw shows
  // that cell from the start, so the robot moves, rest to rest in observed free space, to a
  // pose from which the camera sees it; once per cell; nothing is planned while it moves.
  const RobotConfig robot;
  const CoupledPlanner planner = generousPlanner(robot);
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const EeGoal goal = goalAt(Eigen::Vector3d(5.0, 0.0, 0.6));
  const StartState start = restAt(Eigen::Vector3d(1.5, 0.0, 1.5));
  RecedingHorizonConfig config = generousHorizon();
  config.view = forwardCamera();
  config.look_back_max_m = 1.2;
  RecedingHorizon online(robot, config);
  online.start(1, goal, 0.0);
  const OnlineStep step = online.replan(planner, start, 0.25, map);
  ASSERT_TRUE(step.commit) << step.reason;
  ASSERT_TRUE(step.look_from_elsewhere) << step.reason;
  EXPECT_TRUE(step.look);
  const Eigen::Vector3d cell = step.commitment.contact_cell;
  // Out of view (less the margin) from the start, and no turn shows it better.
  EXPECT_FALSE(config.view.narrowed(config.look_view_margin_rad).sees(cell, start.position, start.yaw));
  double turn = 0.0;
  EXPECT_FALSE(config.view.narrowed(config.look_view_margin_rad).turnToSee(cell, start.position, start.yaw, &turn));
  const CoupledTrajectory& move = step.commitment.trajectory;
  const double T = move.duration();
  const CoupledState end = move.sample(robot, T);
  EXPECT_TRUE(config.view.sees(cell, end.position, end.yaw)) << end.position.transpose() << " yaw " << end.yaw;
  EXPECT_GT((end.position - start.position).norm(), 0.29);
  EXPECT_LE((end.position - start.position).norm(), config.look_back_max_m + 1e-9);
  EXPECT_LT(end.velocity.norm(), 1e-9);
  EXPECT_LT(std::abs(end.yaw_rate), 1e-9);
  EXPECT_FALSE(firstBlockedContact(robot, move, 0.0, T, *map.blockedGrid(), 0.01, 0.0).collides);
  const DynamicLimits limits = planner.config().limits;
  for (double t = 0.0; t <= T; t += 0.01) {
    const CoupledState s = move.sample(robot, t);
    EXPECT_TRUE((s.velocity.cwiseAbs().array() <= limits.v_max.array() + 1e-9).all()) << "t " << t;
    EXPECT_TRUE((move.position.evaluate(t, 2).cwiseAbs().array() <= limits.a_max.array() + 1e-9).all()) << "t " << t;
    EXPECT_LE(std::abs(s.yaw_rate), limits.yaw_rate_max + 1e-9) << "t " << t;
    EXPECT_LT((s.joints - start.joints).norm(), 1e-12);
  }
  // While it moves, nothing is planned (nothing would replace the move).
  online.accept(step);
  const OnlineStep during = online.replan(planner, startStateFrom(move.sample(robot, 0.5 * T)), 0.25 + 0.5 * T, map);
  EXPECT_FALSE(during.planned);
  EXPECT_FALSE(during.commit);
  // The same cell from the same pose again: no second move to look at it.
  const OnlineStep again = online.replan(planner, start, 0.25 + T + 1.0, map);
  ASSERT_LT((again.commitment.contact_cell - cell).norm(), 0.15) << again.reason;
  EXPECT_FALSE(again.look_from_elsewhere) << again.reason;
  // Off: it does not move to look.
  config.look_back_max_m = 0.0;
  EXPECT_FALSE(firstReplan(robot, config, planner, goal, start, map).look_from_elsewhere);
}

TEST(Commitment, TheStridedSweepFindsTheFirstContactOfTheSweepEveryDt) {
  // Where the hull moves slowly (a turn in place, the ends of a move) the sweep samples up to
  // 4 dt apart, no hull vertex moving more than margin / 2 between two samples. A contact that
  // lasts (a move towards unknown space) is found at the time a sample every dt finds it; a
  // brief one it may step over, but never one that samples every dt find with half the margin.
  const RobotConfig robot;
  const am_mapping::OccupancyMap map = observedUpTo(2.0);
  const am_mapping::VoxelGrid& grid = *map.blockedGrid();
  const double dt = 0.02;
  auto everyDt = [&](const CoupledTrajectory& traj, double margin) {
    for (double t = 0.0;; t = std::min(t + dt, traj.duration())) {
      const MapCollision c = firstGridContact(robot, traj, t, t, grid, dt, margin);
      if (c.collides || t >= traj.duration()) return c;
    }
  };
  int hits = 0, clear = 0;
  for (const double x : {0.9, 1.2, 1.4, 1.6}) {  // the turning arm's reach meets x = 2 or not
    StartState start;
    start.position = Eigen::Vector3d(x, 0.3, 1.5);
    start.yaw = M_PI;
    std::vector<CoupledTrajectory> sweeps;
    for (const double to : {0.0, M_PI / 2, 2.5}) sweeps.push_back(lookTrajectory(start, to, 0.1));
    sweeps.push_back(moveToLookTrajectory(start, Eigen::Vector3d(x + 0.8, -0.4, 1.2), 0.5, DynamicLimits{}));
    for (const CoupledTrajectory& sweep : sweeps)
      for (const double margin : {0.05, 0.1}) {
        const MapCollision strided = firstGridContact(robot, sweep, 0.0, sweep.duration(), grid, dt, margin);
        const MapCollision dense = everyDt(sweep, margin);
        ASSERT_EQ(strided.collides, dense.collides) << "x " << x << " margin " << margin;
        EXPECT_NEAR(strided.t, dense.t, 1e-9);
        EXPECT_LT((strided.voxel - dense.voxel).norm(), 1e-12);
        (strided.collides ? hits : clear) += 1;
      }
  }
  EXPECT_GT(hits, 4);
  EXPECT_GT(clear, 4);
  // A turn whose hull front swings out (x + 0.448 m at yaw 0, x + 0.34 at its ends) touches the
  // grown cells beyond x = 2.1 briefly when x is just past the tangent: found by bisection for
  // half the margin, then turns from it out to 1 cm past it.
  auto turnAt = [](double x) {
    StartState start;
    start.position = Eigen::Vector3d(x, 0.3, 1.5);
    start.yaw = -1.4;
    return lookTrajectory(start, 1.4, 0.1);
  };
  for (const double margin : {0.05, 0.1}) {
    double lo = 1.4, hi = 1.8;  // no contact at lo, contact at hi (every dt, half the margin)
    ASSERT_FALSE(everyDt(turnAt(lo), 0.5 * margin).collides);
    ASSERT_TRUE(everyDt(turnAt(hi), 0.5 * margin).collides);
    for (int i = 0; i < 30; ++i) (everyDt(turnAt(0.5 * (lo + hi)), 0.5 * margin).collides ? hi : lo) = 0.5 * (lo + hi);
    for (const double past : {1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) {
      const CoupledTrajectory turn = turnAt(hi + past);
      const MapCollision half = everyDt(turn, 0.5 * margin);
      const MapCollision strided = firstGridContact(robot, turn, 0.0, turn.duration(), grid, dt, margin);
      const MapCollision dense = everyDt(turn, margin);
      ASSERT_TRUE(half.collides);
      ASSERT_TRUE(strided.collides) << "margin " << margin << ", " << past << " m past the tangent";
      EXPECT_LE(strided.t, half.t + 1e-9);
      EXPECT_GE(strided.t, dense.t - 1e-9);  // never a contact that samples every dt would not find
    }
  }
}
