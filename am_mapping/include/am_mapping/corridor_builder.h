// Path search (JPS or OMPL) plus convex decomposition into a safe flight corridor.
// ROS-free; Eigen + OctoMap + OMPL. Units: metres, milliseconds.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_mapping/polyhedron.h"

namespace am_mapping {

enum class SearchMethod { kJps, kOmplRrtConnect, kOmplInformedRrtStar };
/// "jps", "rrt_connect", "informed_rrt_star".
const char* toString(SearchMethod method);
/// Parses the names above; false (out untouched) for anything else.
bool searchMethodFromString(const std::string& name, SearchMethod* out);

enum class CorridorStatus {
  kSuccess = 0,
  kStartOutOfBounds,
  kGoalOutOfBounds,
  kStartOccupied,
  kGoalOccupied,
  kUnreachable,
  kTimeout,
  kDecompositionFailed,
};
const char* toString(CorridorStatus status);

struct CorridorConfig {
  SearchMethod method{SearchMethod::kJps};
  /// m; the path search keeps the path this far from occupied voxels (robot radius + margin).
  double inflation_radius{0.40};
  /// m; each polyhedron is clipped to a box of this half-size around its path segment.
  double local_box_half_size{2.0};
  /// m; faces are pulled in by this much after the decomposition (safety "shrink").
  double shrink_distance{0.0};
  double ompl_time_limit_s{0.5};  ///< s, for the OMPL planners
  /// s; JPS gives up (kTimeout) after this long. An unreachable goal never gets near it (the
  /// free components of the inflated grid, cached per map revision, answer that before any
  /// search); only a very long route through a huge map could.
  double jps_time_limit_s{1.0};
  /// cells (1 .. 16); on grids of more than 1e6 cells JPS is guided by distances on a grid this
  /// many times coarser (jpsSearchGuided: near-shortest paths, fewer jump points on building
  /// maps); 1 = always the exact shortest-path search. Smaller grids always search exactly.
  int jps_coarse_factor{4};
  /// Straight-jump tables (JpsGrid::straightJumps) on grids of 2^18 cells or more: about 2x
  /// faster searches on a large map for a one-off cost per map revision (geb079: 12 bytes a
  /// cell, about 0.13 s). For a large prior map that does not change; off where the map is
  /// rebuilt often (a fresh map per plan, or one that grows in flight), where the build would
  /// cost more than it saves.
  bool jps_jump_tables{false};
  /// Validates; empty when fine, else the reason naming the field and value.
  std::string validate() const;
};

struct CorridorRequest {
  Eigen::Vector3d start{Eigen::Vector3d::Zero()};  ///< m, multirotor start
  Eigen::Vector3d goal{Eigen::Vector3d::Zero()};   ///< m, multirotor goal
  /// Points (m) that must lie inside the FIRST polyhedron, e.g. the start robot hull.
  std::vector<Eigen::Vector3d> start_keep_points;
  /// Points (m) that must lie inside the LAST polyhedron, e.g. the goal robot hull and
  /// the end-effector goal, so the whole robot fits where the arm reaches the goal.
  std::vector<Eigen::Vector3d> goal_keep_points;
  /// Robot shapes around a path point, each as offsets (m, world axes), the most generous
  /// first (e.g. the robot hull swept over every yaw, then the hull at one yaw or another).
  /// When given, each polyhedron is grown to also hold the first shape that fits placed at both
  /// ends of its path segment (none where none fits: a tight search clearance, an opening the
  /// robot passes only in some attitude). By convexity it then holds that shape all along the
  /// segment, and two consecutive ones that hold the same shape share it at their junction:
  /// the robot fits across the join, not only a point. It costs more, smaller polyhedra, so a
  /// caller asks for it when a corridor grown without shapes has an overlap too thin for the
  /// robot (the planner does). Empty: polyhedra around the path alone.
  std::vector<std::vector<Eigen::Vector3d>> path_shapes;
};

struct CorridorResult {
  CorridorStatus status{CorridorStatus::kDecompositionFailed};
  std::string reason;                 ///< human-readable, names the failing point
  Corridor polyhedra;                 ///< start to goal, consecutive ones overlap
  std::vector<Eigen::Vector3d> path;  ///< pruned multirotor path (m), start .. goal
  /// junctions[j] (m) lies strictly inside polyhedra j and j+1 (a path point they share):
  /// a good reference for the waypoint between segments j and j+1. Size polyhedra - 1.
  /// (path.size() need not be polyhedra.size() + 1: segments already covered by the
  /// previous polyhedron are merged, and keep points may get a polyhedron of their own.)
  std::vector<Eigen::Vector3d> junctions;
  int polyhedra_holding_shape{0};  ///< polyhedra grown holding one of the request's path_shapes
  double search_time_ms{0.0};
  double decomposition_time_ms{0.0};
  bool ok() const { return status == CorridorStatus::kSuccess; }
};

/// Thread-safe: build() may run concurrently from several threads on one builder (the
/// inflated grid cache is guarded). Copies share the cache.
class CorridorBuilder {
 public:
  /// Throws std::invalid_argument with CorridorConfig::validate()'s reason.
  explicit CorridorBuilder(const CorridorConfig& config);
  CorridorResult build(const OccupancyMap& map, const CorridorRequest& request) const;
  /// Builds the derived grids (inflated, obstacle surfaces) of the map's current revision
  /// now, so the next build() on it does not pay for them. Optional.
  void prepare(const OccupancyMap& map) const;

  /// Whether build() can put `keep` (m) in a polyhedron: empty when the polyhedron that
  /// build() grows around `point` for keep points that ride on no path segment (its last
  /// resort, CorridorRequest::goal_keep_points around the goal) holds them, else build()'s
  /// reason. A caller choosing among candidate goal poses (the planner's end pose) asks
  /// this, so a pose the decomposition cannot contain is never chosen. Same grids, margins
  /// and local box as build(); about a millisecond on a room-sized map at 0.1 m.
  std::string holdsAround(const OccupancyMap& map, const Eigen::Vector3d& point,
                          const std::vector<Eigen::Vector3d>& keep) const;
  const CorridorConfig& config() const { return config_; }

 private:
  struct Cache;
  static void refresh(Cache& cache, const OccupancyMap& map, const CorridorConfig& config);
  CorridorConfig config_;
  std::shared_ptr<Cache> cache_;
};

}  // namespace am_mapping
