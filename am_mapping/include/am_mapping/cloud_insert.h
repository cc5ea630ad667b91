// The state OccupancyMap::insertCloud() keeps between clouds (src/core/occupancy_map_insert.cpp):
// the marking volume around the sensor and the clamp shadow. ROS- and OctoMap-free, so that
// occupancy_map.h can hold it by value; the OctoMap side is in ray_batch.h.
//
// Both are made of tiles: the 8 x 8 x 8 voxels whose OcTree keys agree but in their lowest three
// bits (one depth-13 node), in Morton order (x in bit 0, y in bit 1, z in bit 2 of each level),
// two bits per voxel (128 bytes a tile: fewer cache lines to touch). A tile's code is the Morton
// code of key >> 3, so (tile code << 9 | index in the tile) is the voxel's Morton code and
// sorted tiles give sorted voxels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace am_mapping {

constexpr int kTileBits = 3;                         ///< tile edge 2^3 voxels
constexpr int kTileCells = 1 << (3 * kTileBits);     ///< 512 voxels per tile
constexpr int kTileBytes = kTileCells / 4;           ///< 2 bits per voxel

/// The 2-bit value of voxel j of a packed tile, and setting it.
inline unsigned tileCell(const uint8_t* tile, unsigned j) { return (tile[j >> 2] >> ((j & 3u) * 2)) & 3u; }
inline void setTileCell(uint8_t* tile, unsigned j, unsigned v) {
  const unsigned shift = (j & 3u) * 2;
  tile[j >> 2] = uint8_t((tile[j >> 2] & ~(3u << shift)) | (v << shift));
}

/// A record, two bits per voxel of the tiles insertCloud() has updated, of which voxels sit
/// exactly at one of the tree's clamping thresholds. OctoMap clamps log-odds, so a miss cannot
/// change a voxel at clamping_thres_min nor a hit one at clamping_thres_max (OcTree::updateNode
/// returns early for them): insertCloud() drops those updates before it reaches the tree.
///
/// What it claims is exact: kAtMin / kAtMax only for a voxel whose log-odds is that threshold
/// now; kOther claims nothing (unknown, in between, or never recorded), so a voxel may always be
/// forgotten. It describes the tree at one map revision (OccupancyMap::revision(), which every
/// writer of the tree changes) with one node count and is trusted only then: any other writer
/// (addBox, clear, markUnknownOccupied, a .bt merge or load, a copy, methods added later) thereby
/// invalidates it, and the next insertCloud() starts it afresh. It covers the tiles updated since
/// (inside the map bounds or not: a lidar's rays leave them), up to kMaxTiles, then starts afresh.
class ClampShadow {
 public:
  enum State : uint8_t { kOther = 0, kAtMin = 1, kAtMax = 2 };
  static constexpr std::size_t kMaxTiles = std::size_t(1) << 16;  ///< 8 MiB, 33 M voxels

  /// True when it was synced at `revision` with a tree of `tree_nodes` nodes.
  bool validFor(uint64_t revision, std::size_t tree_nodes) const {
    return synced_ && revision == revision_ && tree_nodes == tree_nodes_;
  }
  /// Forgets every voxel and takes the tree's clamping thresholds (log-odds).
  void reset(float clamp_min, float clamp_max);
  /// Records that it describes the tree at `revision` with `tree_nodes` nodes.
  void markSynced(uint64_t revision, std::size_t tree_nodes) {
    synced_ = true;
    revision_ = revision;
    tree_nodes_ = tree_nodes;
  }

  /// The tile's 512 states (packed: tileCell()), or nullptr when none is recorded.
  const uint8_t* tile(uint64_t tile_code) const {
    const auto it = index_.find(tile_code);
    return it == index_.end() ? nullptr : &cells_[it->second * kTileBytes];
  }
  /// The tile's states for writing (setTileCell()), added all kOther when missing (the whole
  /// shadow is forgotten first when it holds kMaxTiles). Valid until the next call.
  uint8_t* tileForWrite(uint64_t tile_code);
  State stateOf(float log_odds) const {
    return log_odds <= clamp_min_ ? kAtMin : log_odds >= clamp_max_ ? kAtMax : kOther;
  }
  std::size_t numTiles() const { return index_.size(); }

 private:
  bool synced_{false};
  uint64_t revision_{0};
  std::size_t tree_nodes_{0};
  float clamp_min_{0.0f}, clamp_max_{0.0f};
  std::unordered_map<uint64_t, std::size_t> index_;  ///< tile code -> tile number in cells_
  std::vector<uint8_t> cells_;
};

/// Sum (m) and count of the points of one voxel-grid cell.
struct PointSum {
  double x, y, z;
  uint32_t n;
};

/// insertCloud()'s scratch, kept between calls (not copied with the map).
struct CloudInsertScratch {
  /// The voxel-grid filter: a hash table of cell keys to cells, the cells in first-seen order.
  std::vector<uint64_t> filter_keys;
  std::vector<uint32_t> filter_slots;
  std::vector<PointSum> filter_sums;
  /// The marking volume, packed tiles around the sensor's voxel (1 = free, 2 = occupied; all
  /// zero between calls), a flag per tile and the tiles a call touched.
  std::vector<uint8_t> mark;
  std::vector<uint8_t> tile_touched;
  std::vector<uint32_t> touched;
  /// Per-axis address tables of the volume (see RayMarks in occupancy_map_insert.cpp).
  std::vector<uint32_t> axis_address[3];
  /// The cloud's leaf updates, Morton-coded (ray_batch.h) and sorted, and their results.
  std::vector<uint64_t> codes, sort_buffer, tile_order;
  std::vector<float> values;
  ClampShadow shadow;
};

}  // namespace am_mapping
