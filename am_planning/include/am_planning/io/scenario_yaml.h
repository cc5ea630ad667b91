// Reading scenario files (config/scenarios/*.yaml, schema in issue 3). ROS-free (yaml-cpp).
// Unknown keys are errors; every message names the file, the key and the value.
#pragma once

#include <optional>
#include <string>

#include "am_mapping/map_spec.h"
#include "am_planning/model/arm_chain.h"
#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/planner/planner.h"

namespace am_planning::io {

struct Scenario {
  std::string name;
  std::string file;  ///< the file it was read from
  am_mapping::MapSpec map;
  RobotConfig robot;       ///< from `robot:` (a robot.yaml path relative to the scenario) or defaults
  PlannerConfig planner;   ///< limits, weights and the optional `planner:` section
  PlanRequest request;     ///< start and goal
};

/// Top-level keys: name, map, start, goal, limits, weights (as in the issue) and the optional
/// robot (path), planner {envelope, sphere_radius, safety_margin, position_degree, yaw_degree,
/// joint_degree, max_iterations, max_solve_time_s, max_extra_segments, window_segments,
/// window_commit, corridor {method,
/// inflation_radius, local_box_half_size, shrink_distance, ompl_time_limit_s}}.
/// start: position, yaw, joints (required); velocity, acceleration, yaw_rate, joint_rates.
/// goal: ee_position (required); at most one of ee_direction, ee_direction_range {min, max}.
/// With `arm` (e.g. a URDF's chain), the robot's arm is that chain; start.joints,
/// start.joint_rates and limits.joint_rate_max then have one entry per joint of it (the last
/// is required unless the arm has 2 joints), and each joint rate limit is capped by the
/// chain's velocity limit. Throws ConfigError.
Scenario loadScenario(const std::string& file, const std::optional<ArmChain>& arm = std::nullopt);

Envelope parseEnvelope(const std::string& text, const std::string& where, const std::string& key);

}  // namespace am_planning::io
