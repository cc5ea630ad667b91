// The occupancy map: an octomap::OcTree plus bounds, with the queries the planner needs.
// ROS-free; Eigen + OctoMap only. Units: metres. Not thread-safe by itself: see SharedMap.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "am_mapping/cloud_insert.h"
#include "am_mapping/map_spec.h"
#include "am_mapping/voxel_grid.h"

namespace octomap {
class OcTree;
}

namespace am_mapping {

/// Parameters of point-cloud insertion.
struct CloudInsertConfig {
  double max_range{5.0};        ///< m; beyond it a ray clears free space up to max_range only
  double downsample_voxel{0.0};  ///< m; voxel-grid filter edge before insertion, 0 = map resolution
};

class OccupancyMap {
 public:
  OccupancyMap(const Eigen::Vector3d& bounds_min, const Eigen::Vector3d& bounds_max, double resolution);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// Rasterises spec.boxes (yaw honoured) at spec.resolution and loads spec.octomap_file if set.
  /// Throws std::runtime_error naming the file when a .bt cannot be read.
  static std::unique_ptr<OccupancyMap> fromSpec(const MapSpec& spec);
  /// Loads a .bt file; the bounds are the tree's bounding box. Throws std::runtime_error.
  static std::unique_ptr<OccupancyMap> loadBt(const std::string& path);
  bool saveBt(const std::string& path) const;

  const Eigen::Vector3d& boundsMin() const { return bounds_min_; }
  const Eigen::Vector3d& boundsMax() const { return bounds_max_; }
  double resolution() const;
  bool inBounds(const Eigen::Vector3d& p) const;

  /// True when the voxel holding p is occupied (unknown counts as free).
  bool isOccupied(const Eigen::Vector3d& p) const;
  /// Distance (m) from p to the nearest occupied voxel's surface, capped at max_distance.
  /// Exact. Inside the bounds it uses a distance transform cached per revision (the first
  /// call after a change pays for it: ~1 ms on the scenario maps) and then scans only the
  /// cells that can hold the nearest voxel, so it is cheap enough for many calls.
  double distanceToObstacle(const Eigen::Vector3d& p, double max_distance = 2.0) const;
  /// A lower bound (m) of distanceToObstacle(p) in O(1) from the cached distance transform
  /// (within a cell diagonal of the exact value); 0 outside the bounds. For cheap rejection.
  double distanceLowerBound(const Eigen::Vector3d& p) const;
  /// Centres of every occupied leaf voxel at full resolution (m).
  std::vector<Eigen::Vector3d> occupiedVoxelCentres() const;

  /// Marks every voxel that shares a volume with the (rotated) box as occupied (exact
  /// box-vs-cube test; faces that only touch a voxel do not mark it), so the occupied voxels
  /// cover the box completely. The box is also kept in boxes().
  void addBox(const BoxObstacle& box);
  /// Marks every voxel inside the bounds that `observed` has no node for (space it never
  /// observed: neither free nor occupied) as occupied; `observed` may be this map's own tree.
  /// Returns how many voxels were marked. (src/core/occupancy_map_unknown.cpp)
  std::size_t markUnknownOccupied(const octomap::OcTree& observed);
  /// Marks every never-observed voxel inside the bounds whose centre is within `radius` (m) of
  /// `centre` and farther than `keep_free` (m) from `keep_centre` as occupied; returns how many.
  /// A receding-horizon planner plans on such a copy so that the part of its optimistic plan
  /// near the robot, the part it will commit, stays in observed space. (occupancy_map_unknown.cpp)
  std::size_t markUnknownOccupiedNear(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& keep_centre,
                                      double keep_free);
  /// The same as a copy of this map after markUnknownOccupiedNear(...), without copying the
  /// tree: a read-only view that shares this map's tree (this map must outlive it and stay
  /// unchanged meanwhile) and holds the marked cells in an overlay that isOccupied(),
  /// occupancyGrid() and everything built on it (distances, surfaces) include; its
  /// occupiedVoxelCentres() and numOccupied() count the tree only. (occupancy_map_unknown.cpp)
  std::unique_ptr<const OccupancyMap> withUnknownOccupiedNear(const Eigen::Vector3d& centre, double radius,
                                                             const Eigen::Vector3d& keep_centre, double keep_free) const;
  /// A read-only view like withUnknownOccupiedNear's (this map's tree shared, this map must
  /// outlive it unchanged) in which every cell within `cells` cells (per axis: the cube of
  /// 2 cells + 1 around it) of an occupied cell (overlay included) is occupied too, except
  /// those whose centres lie within `keep_free` (m) of `keep_centre`. A receding-horizon
  /// planner plans on it so that its plan keeps the margin its commitment check demands
  /// from obstacles seen (a plan grazing them is committed only up to there).
  /// (occupancy_map_unknown.cpp)
  std::unique_ptr<const OccupancyMap> withOccupiedGrown(int cells, const Eigen::Vector3d& keep_centre,
                                                        double keep_free) const;
  /// The exact obstacle geometry rasterised into this map by addBox (scenario boxes), in
  /// insertion order; empty for maps from clouds or .bt files. Planners audit against it.
  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  /// True when boxes() is the whole obstacle geometry: every occupied voxel was marked by
  /// addBox (no .bt file, no cloud inserted, no unknown space marked). Planners then work
  /// against the boxes themselves (issue 19: a corridor face may lie on a wall, an opening
  /// keeps its true width) and the voxels are only their conservative picture. False as soon
  /// as anything else wrote the tree: a mixed map (boxes plus sensed or loaded voxels) is
  /// handled as voxels throughout, its boxes still audited exactly. An empty map is exact.
  bool exactGeometry() const { return !voxels_beyond_boxes_; }
  /// Ray-cast insertion of points (map frame) seen from sensor_origin (map frame): the tree
  /// OcTree::insertPointCloud(centroids, origin, max_range) gives for the voxel-grid filter's
  /// centroids, node by node (src/core/occupancy_map_insert.cpp).
  void insertCloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                   const CloudInsertConfig& config);
  /// Marks every voxel whose centre lies within `radius` (m) of `centre` (map frame) and that
  /// was never observed (no node) as observed free, as one free ray update would (a later hit
  /// still makes it occupied); voxels already observed, occupied or free, are left as they are.
  /// For the known-free bubble around the start pose of a map built from clouds. Returns how
  /// many voxels were marked; a new revision when any was. Voxels whose centre `keep(centre)`
  /// holds are left alone too (space known to hold something). (src/core/occupancy_map_free.cpp)
  std::size_t markFreeSphere(const Eigen::Vector3d& centre, double radius,
                             const std::function<bool(const Eigen::Vector3d&)>& keep = nullptr);
  /// The tree as OctoMap binary (OcTree::writeBinaryConst: header + data; voxels free or
  /// occupied at their max-likelihood state, never-observed space without a node). Take it and
  /// revision() under one read lock to know which revision the bytes are.
  /// (src/core/occupancy_map_snapshot.cpp)
  std::vector<uint8_t> octreeBytes() const;
  /// Rebuilds a map from octreeBytes() and the bounds it had: the same voxels free, occupied
  /// and unobserved (no boxes(); a new revision). Throws std::invalid_argument with the reason
  /// when the bytes are not a complete OcTree binary or the bounds are invalid.
  static std::unique_ptr<OccupancyMap> fromOctreeBytes(const std::vector<uint8_t>& bytes,
                                                       const Eigen::Vector3d& bounds_min,
                                                       const Eigen::Vector3d& bounds_max);
  /// Removes every voxel and every box.
  void clear();
  /// Changes on every modification; lets adapters publish only when the map changed.
  /// Values are unique process-wide (a copy keeps its source's value until modified), so
  /// a revision identifies map content for caches keyed by it.
  uint64_t revision() const { return revision_; }

  /// The occupied cells inside the bounds as a dense grid (cells whose centres lie in
  /// the bounds, aligned with the OcTree voxels). Built once per revision, then shared.
  std::shared_ptr<const VoxelGrid> occupancyGrid() const;
  /// The surface cells of occupancyGrid() (occupied cells with a free in-grid 26-neighbour,
  /// see surfaceCells()), built once per revision. Any connected set inside the bounds that
  /// contains a free point and meets an occupied cell meets a surface cell, and the occupied
  /// cell nearest to such a set is a surface cell: exact collision and clearance checks only
  /// need these.
  std::shared_ptr<const VoxelGrid> surfaceGrid() const;
  /// The cells of occupancyGrid()'s extent that are occupied OR were never observed (no tree
  /// node: unknown), i.e. every cell not known to be free; built once per revision, then
  /// shared. What a sensor has not seen free is blocked here: a trajectory that may only
  /// commit to observed free space (issue 18) is checked against it.
  /// (src/core/occupancy_map_unknown.cpp)
  std::shared_ptr<const VoxelGrid> blockedGrid() const;
  /// Number of occupied leaf voxels at full resolution.
  std::size_t numOccupied() const;

  const octomap::OcTree& tree() const { return *tree_; }

 private:
  /// Shared only with views (withUnknownOccupiedNear); every writer calls ownTree() first.
  std::shared_ptr<octomap::OcTree> tree_;
  /// Cells of occupancyGrid()'s extent that count as occupied beyond the tree's (views only).
  std::shared_ptr<const VoxelGrid> overlay_;
  void ownTree();  ///< a private copy of the tree when a view shares it (before any write)
  Eigen::Vector3d bounds_min_, bounds_max_;
  std::vector<BoxObstacle> boxes_;
  bool voxels_beyond_boxes_{false};  ///< see exactGeometry(); set by every writer but addBox
  uint64_t revision_{0};
  void touch();  // new revision after a change; every writer of tree_ must call it (the caches
                 // and insertCloud's clamp shadow are trusted per revision)
  /// Sets to `value` every cell of `g` (this map's grid extent) covered by a leaf that is occupied
  /// (or free, with occupied false). (occupancy_map.cpp)
  void paintLeaves(bool occupied, uint8_t value, VoxelGrid* g) const;
  // The squared distance transform of `grid` (this revision's occupancyGrid()), cached.
  std::shared_ptr<const std::vector<float>> distanceCells(const std::shared_ptr<const VoxelGrid>& grid) const;

  /// insertCloud()'s marking volume and clamp shadow, kept between calls (not copied with the
  /// map; src/core/occupancy_map_insert.cpp, cloud_insert.h).
  CloudInsertScratch insert_scratch_;

  mutable std::mutex cache_mutex_;
  mutable std::shared_ptr<const VoxelGrid> grid_cache_;
  mutable uint64_t grid_cache_revision_{0};
  mutable std::shared_ptr<const VoxelGrid> surface_cache_;
  mutable uint64_t surface_cache_revision_{0};
  mutable std::shared_ptr<const VoxelGrid> blocked_cache_;
  mutable uint64_t blocked_cache_revision_{0};
  mutable std::shared_ptr<const std::vector<float>> edt_cache_;  // squared cells, see squaredDistanceCells
  mutable uint64_t edt_cache_revision_{0};
};

}  // namespace am_mapping
