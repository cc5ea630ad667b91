// The OctoMap side of OccupancyMap::insertCloud() (src/core/ray_batch.cpp): an allocation-free
// copy of OcTree::computeRayKeys, and a batch of leaf updates applied in one pass over the tree
// with the result of one OcTree::updateNode per leaf, but descending each shared path once.
// ROS-free; OctoMap 1.9 only.
#pragma once

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace am_mapping {

/// Calls f(key) for every key OcTree::computeRayKeys(origin, end, ray) puts into `ray`, in the
/// same order (the origin's voxel first, the end's voxel never), with its arithmetic (float
/// direction, double steps: the same voxels bit for bit, tested against it) but no KeyRay and
/// about twice as fast (SSE2 selects where available).
/// Returns false, visiting nothing, when origin or end lies outside the tree's key range.
template <class F>
bool forEachRayKey(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end, F&& f) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  f(key_origin);
  octomap::point3d direction = end - origin;
  const float length = float(direction.norm());
  direction /= length;
  const double res = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : direction(i) < 0.0 ? -1 : 0;
    if (step[i] != 0) {
      double border = tree.keyToCoord(key_origin[i]);
      border += float(step[i] * res * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = res / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The stepping loop, with OctoMap's decisions (the axis of the smallest t_max, ties to the
  // higher axis) and sums, written without branches on the axis, which is unpredictable on a
  // diagonal ray: t += delta & mask adds exactly delta or nothing.
  int k0 = key_origin[0], k1 = key_origin[1], k2 = key_origin[2];
  const int e0 = key_end[0], e1 = key_end[1], e2 = key_end[2];
#if defined(__SSE2__) && !defined(AM_RAY_NO_SSE2)  // AM_RAY_NO_SSE2: the portable loop, for its test
  __m128d t0 = _mm_set_sd(t_max[0]), t1 = _mm_set_sd(t_max[1]), t2 = _mm_set_sd(t_max[2]);
  const __m128d d0 = _mm_set_sd(t_delta[0]), d1 = _mm_set_sd(t_delta[1]), d2 = _mm_set_sd(t_delta[2]);
  const __m128d len = _mm_set_sd(double(length));
  while (true) {
    // x when t0 < t1 and t0 < t2, y when !(t0 < t1) and t1 < t2, else z: the three comparisons
    // at once, not one after the other.
    const __m128d m01 = _mm_cmplt_sd(t0, t1), m02 = _mm_cmplt_sd(t0, t2), m12 = _mm_cmplt_sd(t1, t2);
    const __m128d mx = _mm_and_pd(m01, m02), my = _mm_andnot_pd(m01, m12), mxy = _mm_or_pd(mx, my);
    t0 = _mm_add_sd(t0, _mm_and_pd(d0, mx));
    t1 = _mm_add_sd(t1, _mm_and_pd(d1, my));
    t2 = _mm_add_sd(t2, _mm_andnot_pd(mxy, d2));
    k0 = (k0 + (step[0] & -(_mm_movemask_pd(mx) & 1))) & 0xFFFF;
    k1 = (k1 + (step[1] & -(_mm_movemask_pd(my) & 1))) & 0xFFFF;
    k2 = (k2 + (step[2] & -((_mm_movemask_pd(mxy) & 1) ^ 1))) & 0xFFFF;
    if (k0 == e0 && k1 == e1 && k2 == e2) return true;
    // Past the ray's length without meeting the end voxel (rounding): stop, as OctoMap does.
    if (_mm_comigt_sd(_mm_min_sd(_mm_min_sd(t0, t1), t2), len)) return true;
    f(octomap::OcTreeKey(octomap::key_type(k0), octomap::key_type(k1), octomap::key_type(k2)));
  }
#else
  double t0 = t_max[0], t1 = t_max[1], t2 = t_max[2];
  const double d0 = t_delta[0], d1 = t_delta[1], d2 = t_delta[2], len = length;
  while (true) {
    const bool c01 = t0 < t1;
    const bool x = c01 && t0 < t2, y = !c01 && t1 < t2, z = !x && !y;
    k0 = (k0 + (x ? step[0] : 0)) & 0xFFFF;
    k1 = (k1 + (y ? step[1] : 0)) & 0xFFFF;
    k2 = (k2 + (z ? step[2] : 0)) & 0xFFFF;
    t0 += x ? d0 : 0.0;
    t1 += y ? d1 : 0.0;
    t2 += z ? d2 : 0.0;
    if (k0 == e0 && k1 == e1 && k2 == e2) return true;
    if (std::min(std::min(t0, t1), t2) > len) return true;
    f(octomap::OcTreeKey(octomap::key_type(k0), octomap::key_type(k1), octomap::key_type(k2)));
  }
#endif
}

/// Leaf updates as 64-bit codes: the key's Morton code (bits interleaved x, y, z from the
/// least significant end, so the tree's child index at depth d is bits 3 (15 - d) .. +2)
/// shifted left by one, and the low bit set for a hit (clear for a miss). Sorted codes list
/// the leaves in the tree's depth-first order.
inline uint64_t spreadBits3(uint64_t v) {
  v &= 0xFFFF;
  v = (v | (v << 16)) & 0x0000FF0000FFULL;
  v = (v | (v << 8)) & 0x00F00F00F00FULL;
  v = (v | (v << 4)) & 0x0C30C30C30C3ULL;
  v = (v | (v << 2)) & 0x249249249249ULL;
  return v;
}
inline uint64_t compactBits3(uint64_t v) {
  v &= 0x249249249249ULL;
  v = (v | (v >> 2)) & 0x0C30C30C30C3ULL;
  v = (v | (v >> 4)) & 0x00F00F00F00FULL;
  v = (v | (v >> 8)) & 0x0000FF0000FFULL;
  v = (v | (v >> 16)) & 0xFFFF;
  return v;
}
inline uint64_t leafUpdateCode(const octomap::OcTreeKey& k, bool hit) {
  return ((spreadBits3(k[0]) | (spreadBits3(k[1]) << 1) | (spreadBits3(k[2]) << 2)) << 1) | (hit ? 1u : 0u);
}
inline octomap::OcTreeKey keyOfLeafUpdate(uint64_t code) {
  const uint64_t m = code >> 1;
  return octomap::OcTreeKey(octomap::key_type(compactBits3(m)), octomap::key_type(compactBits3(m >> 1)),
                            octomap::key_type(compactBits3(m >> 2)));
}

/// Sorts codes ascending (LSD radix sort, skipping the digits every code shares); `buffer`
/// is scratch.
void sortLeafUpdates(std::vector<uint64_t>* codes, std::vector<uint64_t>* buffer);

/// Applies the sorted leaf updates (one per key; a hit adds the tree's prob_hit_log, a miss its
/// prob_miss_log, clamped) to `tree` non-lazily: afterwards every voxel, inner node and pruned
/// node equals what OcTree::updateNode(key, hit, false) for each code in any order gives
/// (tested node by node). An update that cannot change its voxel (already at the clamping
/// threshold it moves to, also inside a pruned node) is skipped as updateNode skips it.
/// values[i] is the log-odds of code i's voxel afterwards. One depth-first pass: each node on
/// the way is visited once (updateNode descends from the root per voxel) and recomputed or
/// pruned only when something below it changed; the children of a node are fetched together.
void applyLeafUpdates(octomap::OcTree* tree, const std::vector<uint64_t>& codes, std::vector<float>* values);

}  // namespace am_mapping
