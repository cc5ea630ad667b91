// OccupancyMap::insertCloud: ray insertion of a sensor cloud, with OcTree::insertPointCloud's
// result (tested voxel by voxel) at a fraction of its cost:
//  1. a voxel-grid filter (one centroid per leaf-sized cell);
//  2. the rays cast (OctoMap's ray traversal, ray_batch.h) into a dense byte volume of tiles
//     around the sensor (1 = free, 2 = occupied; occupied wins as in OctoMap), kept all zero
//     between calls, only touched tiles visited;
//  3. the marks read out tile by tile in the tree's (Morton) order, dropping the updates that
//     cannot change their voxel (the clamp shadow, cloud_insert.h);
//  4. the rest applied in one pass over the tree (ray_batch.h), each node on the way visited
//     once, so the cost grows with the cloud, not with the map.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "am_mapping/cloud_insert.h"
#include "am_mapping/occupancy_map.h"
#include "am_mapping/ray_batch.h"

namespace am_mapping {
namespace {

/// Step 1, the voxel-grid filter: one centroid (the mean) per leaf-sized cell, so dense clouds
/// cost per cell, not per point, in the ray casting; non-finite points are skipped. The cells
/// keep the order of their first points: a sensor's scan order, in which neighbouring rays
/// cross the same voxels, so the marking volume stays in the cache. An open-addressing table
/// kept in the scratch (no allocation per cloud: the tree's millions of small blocks make each
/// large allocation expensive).
void voxelGridFilter(const std::vector<Eigen::Vector3d>& points, double leaf, CloudInsertScratch* s) {
  constexpr uint64_t kEmpty = ~uint64_t(0);  // cell keys have 63 bits
  int bits = 4;
  while ((size_t(1) << bits) < 2 * points.size()) ++bits;
  const size_t mask = (size_t(1) << bits) - 1;
  s->filter_keys.assign(mask + 1, kEmpty);
  s->filter_slots.resize(mask + 1);
  std::vector<PointSum>& sums = s->filter_sums;
  sums.clear();
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const uint64_t kx = uint64_t(int64_t(std::floor(p.x() / leaf)) + (1 << 20)) & 0x1FFFFF;
    const uint64_t ky = uint64_t(int64_t(std::floor(p.y() / leaf)) + (1 << 20)) & 0x1FFFFF;
    const uint64_t kz = uint64_t(int64_t(std::floor(p.z() / leaf)) + (1 << 20)) & 0x1FFFFF;
    const uint64_t key = (kx << 42) | (ky << 21) | kz;
    size_t h = size_t((key * 0x9E3779B97F4A7C15ULL) >> (64 - bits));
    while (s->filter_keys[h] != kEmpty && s->filter_keys[h] != key) h = (h + 1) & mask;
    if (s->filter_keys[h] == kEmpty) {
      s->filter_keys[h] = key;
      s->filter_slots[h] = uint32_t(sums.size());
      sums.push_back({p.x(), p.y(), p.z(), 1});
    } else {
      PointSum& a = sums[s->filter_slots[h]];
      a.x += p.x();
      a.y += p.y();
      a.z += p.z();
      ++a.n;
    }
  }
}

Eigen::Vector3d centroid(const PointSum& a) { return Eigen::Vector3d(a.x, a.y, a.z) / a.n; }

uint64_t packKey(const octomap::OcTreeKey& k) {
  return uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32);
}
octomap::OcTreeKey unpackKey(uint64_t p) {
  return octomap::OcTreeKey(octomap::key_type(p & 0xFFFF), octomap::key_type((p >> 16) & 0xFFFF),
                            octomap::key_type(p >> 32));
}

/// The marking of one cloud: a dense volume of tiles (cloud_insert.h) around the sensor's voxel
/// (when it fits in 32 MiB: a 25 m range at 0.1 m), laid out tile after tile (x fastest) with
/// each tile in Morton order, so a ray's steps stay in few cache lines and a sorted list of the
/// touched tiles yields the marks in the tree's order; a hash map holds what falls outside it.
class RayMarks {
 public:
  static constexpr int kTileIndexBits = 20;  ///< a tile's number in the volume, in its sort key

  RayMarks(CloudInsertScratch* s, const octomap::OcTreeKey& centre, int half) : s_(*s) {
    // The same number of tiles wherever the sensor is (the volume is kept between calls).
    const int n = std::min((2 * half) >> kTileBits, 1 << (16 - kTileBits)) + 2;
    int64_t tiles = 1;
    for (int a = 0; a < 3; ++a) {
      tile_lo_[a] = std::max(int(centre[a]) - half, 0) >> kTileBits;
      ntiles_[a] = n;
      tiles *= n;
    }
    dense_ = tiles * kTileBytes <= (int64_t(1) << 25);  // 32 MiB, 134 M voxels (< 2^20 tiles)
    if (!dense_) return;
    // addr(key) = A0[k0 - base0] + A1[k1 - base1] + A2[k2 - base2]: tile number * 512 plus
    // the Morton index inside the tile, split per axis.
    const uint32_t tile_stride[3] = {1, uint32_t(ntiles_[0]), uint32_t(ntiles_[0] * ntiles_[1])};
    for (int a = 0; a < 3; ++a) {
      std::vector<uint32_t>& t = s_.axis_address[a];
      t.resize(size_t(ntiles_[a]) << kTileBits);
      for (size_t d = 0; d < t.size(); ++d)
        t[d] = uint32_t(d >> kTileBits) * tile_stride[a] * kTileCells + uint32_t(spreadBits3(d & 7) << a);
      len_[a] = uint32_t(t.size());
    }
    origin_inside_ = insideWithMargin(centre);
    if (s_.mark.size() < size_t(tiles * kTileBytes)) {
      s_.mark.assign(size_t(tiles * kTileBytes), 0);
      s_.tile_touched.assign(size_t(tiles), 0);
      s_.touched.resize(size_t(tiles) + 1);  // written by index: no call in the ray loop
    }
  }

  void put(const octomap::OcTreeKey& k, uint8_t v) {
    const uint32_t d0 = uint32_t(int(k[0]) - (tile_lo_[0] << kTileBits));
    const uint32_t d1 = uint32_t(int(k[1]) - (tile_lo_[1] << kTileBits));
    const uint32_t d2 = uint32_t(int(k[2]) - (tile_lo_[2] << kTileBits));
    if (dense_ && d0 < len_[0] && d1 < len_[1] && d2 < len_[2]) {
      Volume vol = volume();
      vol.mark(k, v);
      touched_ = vol.touched;
    } else {
      uint8_t& m = sparse_[packKey(k)];
      m = std::max(m, v);
    }
  }

  /// Marks the ray's voxels free (those of OcTree::computeRayKeys(origin, end)).
  void freeRay(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end) {
    octomap::OcTreeKey ke;
    if (!dense_ || !origin_inside_ || !tree.coordToKeyChecked(end, ke) || !insideWithMargin(ke)) {
      forEachRayKey(tree, origin, end, [this](const octomap::OcTreeKey& k) { put(k, 1); });
      return;
    }
    // Both ends two voxels inside the volume: so is every voxel of the ray (it stays in the
    // box of its end voxels, give or take one of rounding), no test per voxel. The volume
    // reaches three voxels beyond max_range: every ray of a dense volume is such a ray.
    // The arrays in locals: the byte stores could alias the vectors' members, which the
    // compiler would then reload at every voxel.
    Volume vol = volume();
    forEachRayKey(tree, origin, end, [&vol](const octomap::OcTreeKey& k) { vol.mark(k, 1); });
    touched_ = vol.touched;
  }

  /// Appends the leaf update code of every marked voxel the shadow does not rule out (a mark
  /// equal to its recorded state: a miss at kAtMin, a hit at kAtMax) to `codes`, sorted, and
  /// clears the marks.
  void drain(const ClampShadow& shadow, std::vector<uint64_t>* codes) {
    std::vector<uint64_t>& order = s_.tile_order;
    order.clear();
    for (uint32_t i = 0; i < touched_; ++i) {
      const uint32_t t = s_.touched[i];
      const uint64_t tx = tile_lo_[0] + t % ntiles_[0], ty = tile_lo_[1] + (t / ntiles_[0]) % ntiles_[1],
                     tz = tile_lo_[2] + t / (ntiles_[0] * ntiles_[1]);
      order.push_back(((spreadBits3(tx) | spreadBits3(ty) << 1 | spreadBits3(tz) << 2) << kTileIndexBits) | t);
    }
    sortLeafUpdates(&order, &s_.sort_buffer);
    for (const uint64_t o : order) {
      const uint64_t tile_code = o >> kTileIndexBits, t = o & ((uint64_t(1) << kTileIndexBits) - 1);
      uint8_t* m = &s_.mark[size_t(t) * kTileBytes];
      const uint8_t* rec = shadow.tile(tile_code);
      const uint64_t base = tile_code << (3 * kTileBits + 1);
      for (int w = 0; w < kTileBytes; w += 8) {
        uint64_t word, known = 0;
        std::memcpy(&word, m + w, 8);
        if (word == 0) continue;
        if (rec != nullptr) std::memcpy(&known, rec + w, 8);
        // The 2-bit fields that are marked and differ from the record (low bit of each field).
        constexpr uint64_t kLow = 0x5555555555555555ULL;
        const uint64_t diff = word ^ known;
        uint64_t want = (word | (word >> 1)) & (diff | (diff >> 1)) & kLow;
        while (want != 0) {
          const int bit = __builtin_ctzll(want);
          const uint64_t j = uint64_t(w) * 4 + uint64_t(bit >> 1);
          codes->push_back(base | (j << 1) | ((word >> (bit + 1)) & 1u));  // field 2: a hit
          want &= want - 1;
        }
      }
      std::memset(m, 0, kTileBytes);  // the volume stays all zero between calls
      s_.tile_touched[size_t(t)] = 0;
    }
    touched_ = 0;
    if (sparse_.empty()) return;
    for (const auto& kv : sparse_) {
      const octomap::OcTreeKey k = unpackKey(kv.first);
      const uint64_t code = leafUpdateCode(k, kv.second == 2);
      const uint8_t* rec = shadow.tile(code >> (1 + 3 * kTileBits));
      if (rec == nullptr || tileCell(rec, unsigned(code >> 1) & (kTileCells - 1)) != kv.second) codes->push_back(code);
    }
    sparse_.clear();
    sortLeafUpdates(codes, &s_.sort_buffer);
  }

 private:
  /// The dense volume's arrays, for marking a voxel inside it.
  struct Volume {
    const uint32_t *a0, *a1, *a2;  ///< the axis address tables
    int b0, b1, b2;                ///< key of local voxel 0 per axis
    uint8_t* cells;
    uint8_t* tile_touched;
    uint32_t* touched_list;
    uint32_t touched;
    /// Without branches on the mark (whether a voxel was marked before is unpredictable).
    void mark(const octomap::OcTreeKey& k, unsigned v) {
      const uint32_t cell = a0[int(k[0]) - b0] + a1[int(k[1]) - b1] + a2[int(k[2]) - b2];
      uint8_t& byte = cells[cell >> 2];
      const unsigned b = byte, shift = (cell & 3u) * 2, m = (b >> shift) & 3u;
      byte = uint8_t((b & ~(3u << shift)) | (std::max(m, v) << shift));
      const uint32_t tile = cell / kTileCells;
      const unsigned fresh = tile_touched[tile] ^ 1u;  // 1: the tile's first mark this cloud
      tile_touched[tile] = 1;
      touched_list[touched] = tile;  // kept only when fresh (the list has a spare slot)
      touched += fresh;
    }
  };
  Volume volume() {
    return Volume{s_.axis_address[0].data(), s_.axis_address[1].data(), s_.axis_address[2].data(),
                  tile_lo_[0] << kTileBits,  tile_lo_[1] << kTileBits,  tile_lo_[2] << kTileBits,
                  s_.mark.data(),            s_.tile_touched.data(),    s_.touched.data(),
                  touched_};
  }

  /// True when the voxels within 2 of k (per axis) lie in the volume.
  bool insideWithMargin(const octomap::OcTreeKey& k) const {
    for (int a = 0; a < 3; ++a) {
      const int d = int(k[a]) - (tile_lo_[a] << kTileBits);
      if (d < 2 || d + 2 >= int(len_[a])) return false;
    }
    return true;
  }

  CloudInsertScratch& s_;
  int tile_lo_[3];
  int ntiles_[3];
  uint32_t len_[3]{0, 0, 0};
  uint32_t touched_{0};  ///< tiles in s_.touched
  bool dense_;
  bool origin_inside_{false};
  std::unordered_map<uint64_t, uint8_t> sparse_;
};

/// Step 2: free along every ray, occupied at every return within range; a return beyond it
/// clears up to max_range only (range <= 0: no limit), as OcTree::computeUpdate does.
void markRays(const octomap::OcTree& tree, const std::vector<PointSum>& cells,
              const Eigen::Vector3d& sensor_origin, double range, RayMarks* marks) {
  const octomap::point3d origin(float(sensor_origin.x()), float(sensor_origin.y()), float(sensor_origin.z()));
  for (const PointSum& sum : cells) {
    const Eigen::Vector3d c = centroid(sum);
    octomap::point3d end(float(c.x()), float(c.y()), float(c.z()));
    const bool hit = range <= 0.0 || (c - sensor_origin).norm() <= range;
    if (!hit) end = origin + (end - origin).normalized() * float(range);  // clear up to max_range only
    marks->freeRay(tree, origin, end);
    octomap::OcTreeKey ek;
    if (hit && tree.coordToKeyChecked(end, ek)) marks->put(ek, 2);
  }
}

}  // namespace

void OccupancyMap::insertCloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                               const CloudInsertConfig& config) {
  const double leaf = config.downsample_voxel > 0.0 ? config.downsample_voxel : resolution();
  CloudInsertScratch& s = insert_scratch_;
  voxelGridFilter(points, leaf, &s);
  const std::vector<PointSum>& cells = s.filter_sums;
  const double res = resolution();
  const double range = config.max_range > 0.0 ? config.max_range : 0.0;
  const octomap::point3d origin(float(sensor_origin.x()), float(sensor_origin.y()), float(sensor_origin.z()));
  octomap::OcTreeKey okey;
  if (!tree_->coordToKeyChecked(origin, okey)) return;
  ownTree();
  double extent = range;
  if (extent <= 0.0)
    for (const PointSum& c : cells) extent = std::max(extent, (centroid(c) - sensor_origin).norm());
  RayMarks marks(&s, okey, int(std::min(std::ceil(extent / res) + 3.0, 65536.0)));
  markRays(*tree_, cells, sensor_origin, range, &marks);

  // Step 3: the clamp shadow is trusted only at the revision it was synced at (see ClampShadow).
  ClampShadow& shadow = s.shadow;
  if (!shadow.validFor(revision_, tree_->size()))
    shadow.reset(tree_->getClampingThresMinLog(), tree_->getClampingThresMaxLog());
  s.codes.clear();
  marks.drain(shadow, &s.codes);

  // Step 4, then the shadow follows the voxels that were updated.
  applyLeafUpdates(tree_.get(), s.codes, &s.values);
  uint64_t last_tile = ~uint64_t(0);
  uint8_t* rec = nullptr;
  for (size_t i = 0; i < s.codes.size(); ++i) {
    const uint64_t tile_code = s.codes[i] >> (1 + 3 * kTileBits);
    if (tile_code != last_tile) {
      rec = shadow.tileForWrite(tile_code);
      last_tile = tile_code;
    }
    setTileCell(rec, unsigned(s.codes[i] >> 1) & (kTileCells - 1), shadow.stateOf(s.values[i]));
  }
  voxels_beyond_boxes_ = true;
  touch();
  shadow.markSynced(revision_, tree_->size());
}

}  // namespace am_mapping
