// One polyhedron of the corridor decomposition, grown around one path segment by greedy
// half-space cutting (in the spirit of Liu et al.'s safe flight corridors): obstacle voxels
// are visited nearest-to-the-segment first; each one not yet cut off gets the plane through
// its cube's support point facing the segment, so the whole voxel cube is excluded, the
// segment and the keep points stay inside, and the polyhedron reaches as far as the obstacles
// allow instead of forming a thin tube.
#include <algorithm>
#include <cstdint>
#include <utility>

#include "corridor_internal.h"

namespace am_mapping::detail {

Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& q) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 < 1e-18) return a;
  return a + ab * std::clamp((q - a).dot(ab) / l2, 0.0, 1.0);
}

Eigen::Vector3d closestOnHull(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q) {
  Eigen::Vector3d x = pts[0];
  for (const auto& p : pts)
    if ((p - q).squaredNorm() < (x - q).squaredNorm()) x = p;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d grad = x - q;
    const Eigen::Vector3d* s = &pts[0];
    for (const auto& p : pts)
      if (grad.dot(p) < grad.dot(*s)) s = &p;
    const Eigen::Vector3d dir = x - *s;
    const double gap = grad.dot(dir);
    if (gap < 1e-12) break;
    const double gamma = std::clamp(gap / dir.squaredNorm(), 0.0, 1.0);
    x -= gamma * dir;
  }
  return x;
}

void localBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
              double box_half, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax, Eigen::Vector3d* lo,
              Eigen::Vector3d* hi) {
  *lo = a.cwiseMin(b);
  *hi = a.cwiseMax(b);
  for (const auto& k : keep) {
    *lo = lo->cwiseMin(k);
    *hi = hi->cwiseMax(k);
  }
  *lo = (lo->array() - box_half).matrix().cwiseMax(bmin);
  *hi = (hi->array() + box_half).matrix().cwiseMin(bmax);
}

std::string startGrowing(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                         double box_half, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax, double keep_margin,
                         GrowStart* g) {
  g->seeds = {a, b};
  g->seeds.insert(g->seeds.end(), keep.begin(), keep.end());
  localBox(a, b, keep, box_half, bmin, bmax, &g->lo, &g->hi);
  g->poly = Polyhedron::fromBox(g->lo, g->hi);
  for (const auto& s : g->seeds)
    if (!g->poly.contains(s, keep_margin))
      return "point " + fmt(s) + " lies outside the map bounds (or within the shrink distance of them)";
  return "";
}

namespace {

struct Voxel {
  double d2;  ///< squared distance of the centre to the segment
  Eigen::Vector3d c;
};

// The segment a-b is the polyhedron's core; the seeds (a, b and the keep points) are what must
// stay keep_margin inside it.
struct Core {
  const Eigen::Vector3d& a;
  const Eigen::Vector3d& b;
  const std::vector<Eigen::Vector3d>& seeds;
  double keep_margin;
};

// The surface voxels (cubes of half-size h) whose cells reach into the box [lo, hi].
std::vector<Voxel> voxelsInBox(const VoxelGrid& surface, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h,
                               const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3i c0 = surface.cellAt((lo.array() - h).matrix()).cwiseMax(Eigen::Vector3i::Zero());
  const Eigen::Vector3i c1 = surface.cellAt((hi.array() + h).matrix()).cwiseMin(surface.size - Eigen::Vector3i::Ones());
  std::vector<Voxel> voxels;
  for (int z = c0.z(); z <= c1.z(); ++z)
    for (int y = c0.y(); y <= c1.y(); ++y) {
      const int64_t row = surface.index({0, y, z});
      for (int x = c0.x(); x <= c1.x(); ++x) {
        if (!surface.cells[size_t(row + x)]) continue;
        const Eigen::Vector3d q = surface.centre({x, y, z});
        voxels.push_back({(q - closestOnSegment(a, b, q)).squaredNorm(), q});
      }
    }
  return voxels;
}

// Cut off when a single face from first_face on leaves the whole voxel cube (centre c,
// half-size h) outside.
bool excludedBy(const Polyhedron& p, int first_face, const Eigen::Vector3d& c, double h) {
  for (int f = first_face; f < p.numFaces(); ++f) {
    const Eigen::Vector3d n = p.A.row(f).transpose();
    if (n.dot(c) - h * n.cwiseAbs().sum() >= p.b(f) - 1e-9) return true;
  }
  return false;
}

// Adds the plane that cuts off the voxel cube (centre c, half-size h) at its support point,
// facing the nearest point of the segment, else of the seeds' hull; false when neither plane
// leaves every seed keep_margin inside.
bool cutOff(const Core& core, const Eigen::Vector3d& c, double h, Polyhedron* poly) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const Eigen::Vector3d foot = attempt == 0 ? closestOnSegment(core.a, core.b, c) : closestOnHull(core.seeds, c);
    Eigen::Vector3d n = c - foot;
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = n.dot(c) - h * n.cwiseAbs().sum();  // the cube's support towards the seeds
    bool ok = true;
    for (const auto& s : core.seeds)
      if (n.dot(s) > d - core.keep_margin) {
        ok = false;
        break;
      }
    if (!ok) continue;
    poly->addHalfSpace(n, d);
    return true;
  }
  return false;
}

// Why the voxel cube at c (half-size h) cannot be cut off: it touches the segment itself, or
// only the keep points' hull with it.
std::string inseparable(const Core& core, const Eigen::Vector3d& c, double h) {
  const bool on_path = (c - closestOnSegment(core.a, core.b, c)).cwiseAbs().maxCoeff() <= h + 1e-9;
  return std::string(on_path ? "path segment " : "keep points with segment ") + fmt(core.a) + " - " + fmt(core.b) +
         " cannot be separated from the occupied voxel at " + fmt(c);
}

// Cuts every voxel (cubes of half-size h) off the polyhedron. Empty reason on success.
std::string cutOffNearestFirst(const Core& core, double h, std::vector<Voxel>* voxels, Polyhedron* poly) {
  // Nearest first, in chunks: after each chunk the voxels that the new planes already cut
  // off are dropped, so only a small part of a large box is ever sorted.
  const size_t kChunk = 1024;
  size_t begin = 0;
  int faces_seen = 0;
  while (begin < voxels->size()) {
    size_t end = std::min(voxels->size(), begin + kChunk);
    auto by_d2 = [](const Voxel& u, const Voxel& v) { return u.d2 < v.d2; };
    if (end < voxels->size())
      std::nth_element(voxels->begin() + long(begin), voxels->begin() + long(end), voxels->end(), by_d2);
    std::sort(voxels->begin() + long(begin), voxels->begin() + long(end), by_d2);
    for (size_t vi = begin; vi < end; ++vi) {
      const Voxel& v = (*voxels)[vi];
      if (excludedBy(*poly, 0, v.c, h)) continue;
      if (!cutOff(core, v.c, h, poly)) return inseparable(core, v.c, h);
    }
    begin = end;
    if (poly->numFaces() > faces_seen && begin < voxels->size()) {
      // Drop what the planes added since the last filtering already exclude.
      const int from = faces_seen;
      auto keep_end = std::remove_if(voxels->begin() + long(begin), voxels->end(),
                                     [&](const Voxel& v) { return excludedBy(*poly, from, v.c, h); });
      voxels->erase(keep_end, voxels->end());
      faces_seen = poly->numFaces();
    }
  }
  return "";
}

}  // namespace

std::string growPolyhedron(const VoxelGrid& surface, const Eigen::Vector3d& bmin, const Eigen::Vector3d& bmax,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Eigen::Vector3d>& keep,
                           double box_half, double keep_margin, Polyhedron* out) {
  GrowStart g;
  const std::string outside = startGrowing(a, b, keep, box_half, bmin, bmax, keep_margin, &g);
  if (!outside.empty()) return outside;
  const std::vector<Eigen::Vector3d>& seeds = g.seeds;
  const Eigen::Vector3d &lo = g.lo, &hi = g.hi;
  Polyhedron& poly = g.poly;

  const double h = 0.5 * surface.resolution;
  std::vector<Voxel> voxels = voxelsInBox(surface, lo, hi, h, a, b);
  const std::string why = cutOffNearestFirst(Core{a, b, seeds, keep_margin}, h, &voxels, &poly);
  if (!why.empty()) return why;
  poly.seed = 0.5 * (a + b);
  *out = std::move(poly);
  return "";
}

}  // namespace am_mapping::detail
