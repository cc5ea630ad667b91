// Seeded generators of constrained scenes (issue 12): windows, recesses, pillar forests,
// slaloms and random routes on given maps (the real building map, the paper's maps). Every
// instance is feasible by construction: it is built around a known motion of the robot (a
// polyline of body positions flown slowly at the start yaw and joints, so its tilt can be made
// arbitrarily small) whose hull keeps at least `clearance` from every voxel a conservative
// rasterization of the obstacles can mark, checked with the exact hull-vs-box test. The EE
// goal is where that motion ends. ROS-free; Eigen + am_mapping core. Units: metres, radians.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "am_mapping/map_spec.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/voxel_grid.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/planner/planner.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning::families {

/// What a hull is checked against: solid boxes (exact), and/or the occupied voxels of a map
/// (each voxel as a cube, exact), for maps that have no boxes (.bt files).
struct ObstacleSet {
  std::vector<am_mapping::BoxObstacle> boxes;
  std::shared_ptr<const am_mapping::OccupancyMap> voxels;  ///< null: boxes only
};

/// True when the convex hull of `hull` (world points) keeps at least `clearance` (m) from every
/// obstacle: no intersection with any box / voxel cube grown by `clearance` on every face
/// (conservative: the grown box contains every point within `clearance` of the box).
bool hullClear(const std::vector<Eigen::Vector3d>& hull, const ObstacleSet& obstacles, double clearance);

/// One generated scene: a map, a plan request and the known collision-free motion.
struct SceneInstance {
  std::string family;  ///< "window", "recess", "pillars", "slalom", "building", "paper_s1", ...
  int index{0};
  uint32_t seed{0};
  std::string label;  ///< the generated parameters, e.g. "w=0.80 h=0.60"
  am_mapping::MapSpec map;  ///< boxes, bounds, resolution (the boxes are the audit's truth)
  std::shared_ptr<const am_mapping::OccupancyMap> occupancy;  ///< the map the planner gets
  PlanRequest request;
  std::vector<Eigen::Vector3d> witness;  ///< body path of the known motion (start yaw and joints)
  double route_length_m{0.0};            ///< length of the witness path
  /// The exact obstacles of this scene (boxes; the voxels for a .bt map).
  ObstacleSet obstacles() const;
};

struct FamilyConfig {
  RobotConfig robot;
  double clearance{0.05};   ///< m, hull of the known motion to every voxel a rasterization may mark
  double resolution{0.1};   ///< m, map resolution of the generated box scenes
  double witness_step{0.02};  ///< m, spacing of the witness hull checks along its path
  int max_attempts{200};    ///< resamples of one instance before giving up (std::runtime_error)
  /// true: known motions keep `clearance` plus one voxel from the boxes, so that even their
  /// conservative voxels leave the motion free; false: `clearance` from the true boxes only,
  /// for maps planned as exact geometry (issue 19; the recesses, `recess_tight` in the bench).
  bool voxel_slack{true};
  /// rad, the arm carried folded forward through the box families' known motions (windows,
  /// pillars, slaloms; the shipped scenarios' start joints). One entry per joint of robot's arm.
  JointVector carry_joints{jointVector({0.6, -0.9})};
  /// The arm held straight out along body +x in the recesses: th * straight_arm for a random th
  /// in [0.4, 0.8] rad (the pitch-pitch arm: (th, -th)). One entry per joint of robot's arm.
  JointVector straight_arm{jointVector({1.0, -1.0})};
};

/// Wall with a window of w x h (m): w from 1.2 down to the smallest the hull passes at the start
/// yaw with `clearance` + one voxel each side (likewise h); random wall position and yaw.
/// `sweep` in [0, 1] picks the size along that range (0: 1.2 m, 1: the smallest). No direction.
SceneInstance makeWindow(const FamilyConfig& cfg, uint32_t seed, double sweep);
/// Issue 19's yawed window: a 0.3 m wall with a `width` x 0.8 m window (centre 1.2 m up), the
/// wall turned by `wall_yaw` (rad) about the window's centre above the origin; the robot
/// starts at rest 1.5 m before the wall facing it, arm carried, and the EE goal lies 1.6 m
/// behind it. The known motion is the level hull flown straight through the middle of the
/// window, clear of the true boxes by `clearance` (m; at most half the room the opening
/// leaves beside the hull minus 5 mm; an opening that leaves less than 1 cm throws
/// std::runtime_error): unlike the other families NOT by one voxel more, because the voxels
/// a yawed wall marks are what this family measures. No direction.
SceneInstance makeYawedWindow(const FamilyConfig& cfg, double width, double wall_yaw);
/// Kinds of recess an EE goal lies in.
enum class RecessKind {
  kShelfBay,    ///< a bay in a block, random 0.45-0.9 x 0.3-0.6 x 0.3-0.6 m, EE 0-0.2 m inside
  kDeepBay,     ///< a bay the hull enters: EE 0.2-0.45 m inside, opening swept down to the hull
  kWallHole,    ///< a hole through a thick wall (no back), as the deep bay otherwise
  kUnderTable,  ///< a table top on four legs, the robot flies under it, EE 0.2-0.45 m in
};
const char* toString(RecessKind k);
/// A recess of the given kind, approach heading along one of the map axes; fixed direction
/// into the recess, or a range around it. For the kinds the hull enters, `sweep` in [0, 1]
/// picks the opening (the table's free height) from generous (0) to the smallest the level
/// hull passes with the clearance + one voxel each side (1). The known motion ends with a
/// pre-approach 1 m out on the approach axis and a straight move in along it.
SceneInstance makeRecess(const FamilyConfig& cfg, uint32_t seed, bool range_direction,
                         RecessKind kind = RecessKind::kShelfBay, double sweep = 0.0);
/// An 8 m x 8 m field of yawed 0.3 m pillars (floor to ceiling) at `density` per m^2, corner
/// to corner; pillars that would block the known motion are left out.
SceneInstance makePillars(const FamilyConfig& cfg, uint32_t seed, double density);
/// k walls across the route with alternating 1.2 m gaps.
SceneInstance makeSlalom(const FamilyConfig& cfg, uint32_t seed, int walls);
/// Random routes on a given map, flown with the arm folded under the body: start and body goal
/// at least `min_distance` apart, drawn from the free cells connected to `anchor` (at the
/// search clearance) whose height is within `z_band` of the anchor's; the known motion is a JPS
/// path searched at the folded hull's radius + clearance (+ voxel slack), whose hull is then
/// verified against the map's boxes (`spec.boxes`), or against its voxels when it has none. With `fixed_direction` the goal direction is the one
/// the known motion arrives with. Throws std::runtime_error when the anchor is not free.
class RouteGenerator {
 public:
  RouteGenerator(const FamilyConfig& cfg, std::string family, am_mapping::MapSpec spec,
                 std::shared_ptr<const am_mapping::OccupancyMap> map, double min_distance,
                 const Eigen::Vector3d& anchor, double z_band);
  SceneInstance make(uint32_t seed, bool fixed_direction) const;

 private:
  FamilyConfig cfg_;
  std::string family_;
  am_mapping::MapSpec spec_;
  std::shared_ptr<const am_mapping::OccupancyMap> map_;
  double min_distance_;
  std::vector<std::pair<double, am_mapping::VoxelGrid>> searches_;  ///< (clearance, inflated grid), generous first
  std::vector<Eigen::Vector3d> cells_;  ///< centres of the free cells start and goal are drawn from
};

}  // namespace am_planning::families
