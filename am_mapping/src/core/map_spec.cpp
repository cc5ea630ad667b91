#include "am_mapping/map_spec.h"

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
  // Cell k overlaps when (k + 1) res > lo + depth and k res < hi - depth.
  *first = static_cast<int>(std::floor((lo + depth) / res));
  *last = static_cast<int>(std::ceil((hi - depth) / res)) - 1;
}

std::string MapSpec::validate() const {
  std::ostringstream why;
  if ((bounds_min.array() >= bounds_max.array()).any()) why << "map.bounds: min must be < max per axis; ";
  if (!(resolution > 0.0)) why << "map.resolution must be > 0 (got " << resolution << "); ";
  for (size_t i = 0; i < boxes.size(); ++i)
    if ((boxes[i].min.array() >= boxes[i].max.array()).any())
      why << "map.boxes[" << i << "]: min must be < max per axis; ";
  return why.str();
}

}  // namespace am_mapping
