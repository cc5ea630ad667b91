// ClampShadow (am_mapping/cloud_insert.h).
#include "am_mapping/cloud_insert.h"

namespace am_mapping {

void ClampShadow::reset(float clamp_min, float clamp_max) {
  synced_ = false;
  clamp_min_ = clamp_min;
  clamp_max_ = clamp_max;
  index_.clear();
  cells_.clear();
  // Room for every tile at once, so that growing never frees a large block (glibc then walks
  // every small free chunk, which the tree's pruning leaves by the thousand): the tile storage
  // is address space until written, the hash buckets 0.5 MiB.
  cells_.reserve(kMaxTiles * kTileBytes);
  index_.reserve(kMaxTiles);
}

uint8_t* ClampShadow::tileForWrite(uint64_t tile_code) {
  auto it = index_.find(tile_code);
  if (it == index_.end()) {
    if (index_.size() >= kMaxTiles) reset(clamp_min_, clamp_max_);
    it = index_.emplace(tile_code, index_.size()).first;
    cells_.resize(cells_.size() + kTileBytes, 0);  // all kOther
  }
  return &cells_[it->second * kTileBytes];
}

}  // namespace am_mapping
