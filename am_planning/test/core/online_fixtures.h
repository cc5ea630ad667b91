// Fixtures of the commitment and receding-horizon tests (commitment_test, look_test): a map
// observed free up to a plane, planners and horizons that never stop on the wall clock, a camera view.
#pragma once

#include <algorithm>
#include <cmath>

#include "am_planning/online/receding_horizon.h"
#include "am_planning/safety/commitment.h"

namespace am_planning {
namespace test_online {

/// A map of [-2, 7] x [-3, 3] x [0, 3] at 0.1 m whose space x < x_free is observed free (rays
/// along +x from x = -1.95 that end beyond max range, so they clear free space only).
inline am_mapping::OccupancyMap observedUpTo(double x_free) {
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
inline double unknownEdge(const am_mapping::OccupancyMap& map) {
  const auto blocked = map.blockedGrid();
  for (double x = -1.95; x < 7.0; x += 0.1)
    if (blocked->blockedAt(Eigen::Vector3d(x, 0.0, 1.5))) return std::round((x - 0.05) * 10.0) / 10.0;
  return 7.0;
}

inline double hullFront(const RobotConfig& robot, const CoupledState& s) {
  double x = -1e9;
  for (const auto& p : robotHullWorld(robot, s)) x = std::max(x, p.x());
  return x;
}

/// A planner and a receding horizon that never stop on the wall clock (reproducible on a
/// loaded machine), the horizon stalling after 3 s.
inline CoupledPlanner generousPlanner(const RobotConfig& robot) {
  PlannerConfig cfg;
  cfg.max_solve_time_s = 60.0;
  cfg.corridor.jps_time_limit_s = 10.0;
  return CoupledPlanner(robot, cfg);
}

/// A D435-class camera at the front of the body, level (config/sensor.yaml's camera).
inline SensorView forwardCamera() {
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
inline OnlineStep firstReplan(const RobotConfig& robot, const RecedingHorizonConfig& config, const CoupledPlanner& planner,
                       const EeGoal& goal, const StartState& start, const am_mapping::OccupancyMap& map) {
  RecedingHorizon online(robot, config);
  online.start(1, goal, 0.0);
  return online.replan(planner, start, 0.25, map);
}

inline RecedingHorizonConfig generousHorizon() {
  RecedingHorizonConfig config;
  config.stall_timeout_s = 3.0;
  config.max_solve_time_s = config.rest_max_solve_time_s = 60.0;
  return config;
}


/// A goal for the end-effector at `position` (m), direction free.
inline EeGoal goalAt(const Eigen::Vector3d& position) {
  EeGoal goal;
  goal.position = position;
  return goal;
}

/// At rest at `position` (m), yawed `yaw` (rad), the default joints.
inline StartState restAt(const Eigen::Vector3d& position, double yaw = 0.0) {
  StartState start;
  start.position = position;
  start.yaw = yaw;
  return start;
}

}  // namespace test_online
}  // namespace am_planning
