#include "am_mapping/map_spec.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace am_mapping {

bool BoxObstacle::contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  // Rotate p into the box frame (inverse yaw about the vertical centre axis).
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - centre;
  const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  return (local.cwiseAbs().array() <= (half.array() + margin)).all();
}

double BoxObstacle::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - centre;
  const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  return (local.cwiseAbs() - half).cwiseMax(0.0).norm();
}

Eigen::Vector3d BoxObstacle::closestPoint(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - centre;
  const Eigen::Vector3d local =
      Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()).cwiseMax(-half).cwiseMin(half);
  return centre + Eigen::Vector3d(c * local.x() - s * local.y(), s * local.x() + c * local.y(), local.z());
}

std::vector<Eigen::Vector3d> BoxObstacle::corners() const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d l((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(), (k & 4) ? half.z() : -half.z());
    out.push_back(centre + Eigen::Vector3d(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z()));
  }
  return out;
}

std::vector<Eigen::Vector3d> BoxObstacle::faceNormals() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d ux(c, s, 0.0), uy(-s, c, 0.0), uz = Eigen::Vector3d::UnitZ();
  return {ux, -ux, uy, -uy, uz, -uz};
}

Eigen::Vector3d BoxObstacle::alignedHalfExtents() const {
  const Eigen::Vector3d half = 0.5 * (max - min);
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  return Eigen::Vector3d(c * half.x() + s * half.y(), s * half.x() + c * half.y(), half.z());
}

bool BoxObstacle::overlapsAlignedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double depth) const {
  const Eigen::Vector3d centre = 0.5 * (min + max);
  const Eigen::Vector3d half = 0.5 * (max - min);
  // z: plain interval overlap.
  if (std::min(hi.z(), max.z()) - std::max(lo.z(), min.z()) <= depth) return false;
  // xy: rectangle [lo, hi] against the rectangle (centre, half, yaw); axes x, y, u, v.
  const Eigen::Vector2d q = 0.5 * (lo + hi).head<2>() - centre.head<2>();  // aligned centre, box-relative
  const Eigen::Vector2d qh = 0.5 * (hi - lo).head<2>();
  const Eigen::Vector3d ext = alignedHalfExtents();
  for (int a = 0; a < 2; ++a)
    if (qh(a) + ext(a) - std::abs(q(a)) <= depth) return false;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d u(c, s), v(-s, c);
  const Eigen::Vector2d hb = half.head<2>();
  if (hb.x() + qh.x() * std::abs(u.x()) + qh.y() * std::abs(u.y()) - std::abs(q.dot(u)) <= depth) return false;
  if (hb.y() + qh.x() * std::abs(v.x()) + qh.y() * std::abs(v.y()) - std::abs(q.dot(v)) <= depth) return false;
  return true;
}

void overlappingCells(double lo, double hi, double res, int* first, int* last, double depth) {
  // Cell k overlaps when (k + 1) res > lo + depth and k res < hi - depth. Clamped to the
  // int range (OctoMap keys span far less), so that no input overflows the conversion.
  const double lim = 1e9;
  *first = static_cast<int>(std::clamp(std::floor((lo + depth) / res), -lim, lim));
  *last = static_cast<int>(std::clamp(std::ceil((hi - depth) / res) - 1.0, -lim - 1.0, lim));
}

std::string MapSpec::validate() const {
  std::ostringstream why;
  if (!bounds_min.allFinite() || !bounds_max.allFinite()) why << "map.bounds must be finite; ";
  if ((bounds_min.array() >= bounds_max.array()).any()) why << "map.bounds: min must be < max per axis; ";
  if (!(resolution > 0.0) || !std::isfinite(resolution)) why << "map.resolution must be > 0 (got " << resolution << "); ";
  else if (bounds_min.allFinite() && bounds_max.allFinite()) {
    // The dense grids derived from the map hold a byte per voxel: refuse what cannot be held.
    const Eigen::Array3d cells = ((bounds_max - bounds_min).array() / resolution).ceil();
    if ((cells > 0).all() && cells.prod() > kMaxVoxels)
      why << "map: " << cells.prod() << " voxels (bounds / resolution) exceed the limit of " << kMaxVoxels << "; ";
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    const std::string bad = boxes[i].validate();
    if (!bad.empty()) why << "map.boxes[" << i << "]: " << bad << "; ";
  }
  return why.str();
}

std::string BoxObstacle::validate() const {
  if (!min.allFinite() || !max.allFinite() || !std::isfinite(yaw)) return "min, max and yaw must be finite";
  if ((min.array() >= max.array()).any()) return "min must be < max per axis";
  return "";
}

}  // namespace am_mapping
