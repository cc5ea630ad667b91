// Seeded random box worlds for property tests and the safety sweep (issue 11): the S2-sized
// map, 3-8 solid boxes whose sizes and positions are not on the voxel grid, about half of them
// yawed; a random start whose hull is free; a random end-effector goal with no, a fixed or a
// range direction. Also the exact safety verdict of a plan on such a world. ROS-free.
// Units: metres, radians.
#pragma once

#include <cstdint>
#include <string>

#include "am_mapping/map_spec.h"
#include "am_mapping/occupancy_map.h"
#include "am_planning/planner/planner.h"

namespace am_planning {

struct RandomWorldConfig {
  int min_boxes{3};
  int max_boxes{8};
  double min_box_size{0.2};      ///< m, footprint edge
  double max_box_size{1.2};      ///< m
  double yawed_fraction{0.5};    ///< share of boxes rotated about z
  double start_clearance{0.15};  ///< m, start hull to every box (> half a voxel diagonal)
  double goal_clearance{0.12};   ///< m, end-effector goal point to every box
  int max_draws{500};            ///< attempts to draw a free start / goal before giving up
};

struct RandomWorld {
  uint32_t seed{0};
  am_mapping::MapSpec map;
  PlanRequest request;
  bool valid{false};  ///< false when no free start or goal was found within max_draws
};

/// Direction mode cycles with the seed: seed % 3 == 0 none, 1 fixed, 2 range.
RandomWorld makeRandomWorld(uint32_t seed, const RobotConfig& robot, const RandomWorldConfig& config = RandomWorldConfig());

/// The independent verdict on a plan: the exact audit every `dt` against the boxes and the
/// voxels of `map`. `unsafe` is a success whose hull comes closer than 0 to a box or a
/// voxel, or that leaves the map bounds.
struct SafetyVerdict {
  bool success{false};
  bool unsafe{false};
  double min_box_separation_m{TrajectoryAudit::kSeparationCap};
  double min_voxel_separation_m{TrajectoryAudit::kSeparationCap};
  std::string audit_violation;  ///< the audit's first violation of any kind ("" when none)
};
SafetyVerdict judgePlan(const RobotConfig& robot, const PlannerConfig& config, const RandomWorld& world,
                        const am_mapping::OccupancyMap& map, const PlanResult& result, double dt);

}  // namespace am_planning
