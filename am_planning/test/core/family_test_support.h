// Shared by the gtests that plan scene-family instances (scene_families_test,
// windowed_solve_test): the shipped robot and planner caps generous enough that outcomes do not
// depend on the machine's load (functional tests, no timing).
#pragma once

#include <string>

#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/planner/planner.h"
#include "am_planning/scenes/scene_families.h"

namespace am_planning::test {

/// The family generators' config with the shipped robot (config/robot.yaml).
inline families::FamilyConfig familyConfig() {
  families::FamilyConfig fc;
  fc.robot = io::loadRobotConfig(std::string(AM_CONFIG_DIR) + "/robot.yaml");
  return fc;
}

/// The shipped planner defaults with 60 s caps on the solve and the path search.
inline PlannerConfig generousPlannerConfig() {
  PlannerConfig pc;
  pc.max_solve_time_s = 60.0;
  pc.corridor.jps_time_limit_s = 60.0;
  return pc;
}

}  // namespace am_planning::test
