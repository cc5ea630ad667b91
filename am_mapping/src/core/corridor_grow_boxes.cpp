// One polyhedron of the corridor decomposition grown against exact obstacle boxes (issue 19):
// the same greedy cutting as corridor_grow.cpp, but each obstacle is a (yawed) box rather than
// the voxel cubes a conservative rasterisation marks for it, so a face can lie on the box's
// own face and an opening keeps its true width. A box is cut off by the plane through its
// support point facing the segment's nearest point (the closest pair of segment and box);
// when that plane would cut a keep point off, by the best of the plane facing the keep
// points' hull and the box's own face planes.
#include <algorithm>
#include <cmath>

#include "corridor_internal.h"

namespace am_mapping::detail {

namespace {

/// The closest pair (on the segment or the seeds' hull, on the box) by alternating
/// projections between the two convex sets; `onSet` projects onto the first one.
template <typename Project>
void closestPair(const BoxObstacle& box, const Eigen::Vector3d& start, Project onSet, Eigen::Vector3d* p,
                 Eigen::Vector3d* q) {
  *p = onSet(start);
  *q = box.closestPoint(*p);
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d p2 = onSet(*q);
    const Eigen::Vector3d q2 = box.closestPoint(p2);
    const bool settled = (p2 - *p).squaredNorm() < 1e-14 && (q2 - *q).squaredNorm() < 1e-14;
    *p = p2;
    *q = q2;
    if (settled) break;
  }
}

/// The support of the box along n: min over its corners of n.x (the box lies in n.x >= it).
double support(const std::vector<Eigen::Vector3d>& corners, const Eigen::Vector3d& n) {
  double d = 1e300;
  for (const auto& c : corners) d = std::min(d, n.dot(c));
  return d;
}

/// How far inside the plane n.x <= d the seeds stay at least.
double slack(const std::vector<Eigen::Vector3d>& seeds, const Eigen::Vector3d& n, double d) {
  double worst = 1e300;
  for (const auto& s : seeds) worst = std::min(worst, d - n.dot(s));
  return worst;
}

struct BoxItem {
  double d2;  ///< squared distance of the box to the segment
  const BoxObstacle* box;
  std::vector<Eigen::Vector3d> corners;
};

bool excludedBy(const Polyhedron& p, const std::vector<Eigen::Vector3d>& corners) {
  for (int f = 0; f < p.numFaces(); ++f)
    if (support(corners, p.A.row(f).transpose()) >= p.b(f) - 1e-9) return true;
  return false;
}

/// Adds the plane that cuts the box off; false when no candidate keeps every seed margin inside.
bool cutOffBox(const BoxItem& item, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const std::vector<Eigen::Vector3d>& seeds, double margin, Polyhedron* poly) {
  const BoxObstacle& box = *item.box;
  Eigen::Vector3d p, q;
  closestPair(box, 0.5 * (a + b), [&](const Eigen::Vector3d& x) { return closestOnSegment(a, b, x); }, &p, &q);
  if ((q - p).norm() > 1e-9) {
    const Eigen::Vector3d n = (q - p).normalized();
    const double d = support(item.corners, n);
    if (slack(seeds, n, d) >= margin) {
      poly->addHalfSpace(n, d);
      return true;
    }
  }
  std::vector<Eigen::Vector3d> normals;
  closestPair(box, p, [&](const Eigen::Vector3d& x) { return closestOnHull(seeds, x); }, &p, &q);
  if ((q - p).norm() > 1e-9) normals.push_back((q - p).normalized());
  for (const auto& u : box.faceNormals()) normals.push_back(-u);  // the plane of the face with normal u
  double best = margin;
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  for (const auto& n : normals) {
    const double s = slack(seeds, n, support(item.corners, n));
    if (s >= best) best = s, best_n = n;
  }
  if (best_n.squaredNorm() == 0.0) return false;
  poly->addHalfSpace(best_n, support(item.corners, best_n));
  return true;
}

}  // namespace

/// The cells of `grid`'s extent whose centre lies within `radius` (m) of one of the boxes: the
/// inflation of exact geometry (the voxel inflation grows the boxes' conservative picture).
VoxelGrid inflateBoxes(const VoxelGrid& grid, const std::vector<BoxObstacle>& boxes, double radius) {
  VoxelGrid out = grid;
  std::fill(out.cells.begin(), out.cells.end(), uint8_t(0));
  for (const BoxObstacle& box : boxes) {
    const Eigen::Vector3d c = 0.5 * (box.min + box.max), e = box.alignedHalfExtents().array() + radius;
    const Eigen::Vector3i lo = out.cellAt(c - e).cwiseMax(0), hi = out.cellAt(c + e).cwiseMin(out.size - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i cell(x, y, z);
          if (box.distance(out.centre(cell)) <= radius) out.cells[size_t(out.index(cell))] = 1;
        }
  }
  return out;
}

std::string growPolyhedronAgainstBoxes(const std::vector<BoxObstacle>& boxes, const Eigen::Vector3d& bmin,
                                       const Eigen::Vector3d& bmax, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const std::vector<Eigen::Vector3d>& keep, double box_half, double keep_margin,
                                       Polyhedron* out) {
  GrowStart g;
  const std::string outside = startGrowing(a, b, keep, box_half, bmin, bmax, keep_margin, &g);
  if (!outside.empty()) return outside;
  const std::vector<Eigen::Vector3d>& seeds = g.seeds;
  Polyhedron& poly = g.poly;
  std::vector<BoxItem> items;
  for (const auto& box : boxes) {
    if (!box.overlapsAlignedBox(g.lo, g.hi, 0.0)) continue;
    Eigen::Vector3d p, q;
    closestPair(box, 0.5 * (a + b), [&](const Eigen::Vector3d& x) { return closestOnSegment(a, b, x); }, &p, &q);
    items.push_back({(q - p).squaredNorm(), &box, box.corners()});
  }
  std::sort(items.begin(), items.end(), [](const BoxItem& u, const BoxItem& v) { return u.d2 < v.d2; });
  for (const BoxItem& item : items) {
    if (excludedBy(poly, item.corners)) continue;
    if (!cutOffBox(item, a, b, seeds, keep_margin, &poly)) {
      const bool on_path = item.d2 < 1e-18;
      return std::string(on_path ? "path segment " : "keep points with segment ") + fmt(a) + " - " + fmt(b) +
             " cannot be separated from the obstacle box " + fmt(item.box->min) + " .. " + fmt(item.box->max);
    }
  }
  poly.seed = 0.5 * (a + b);
  *out = std::move(poly);
  return "";
}

}  // namespace am_mapping::detail
