#include "am_mapping/polyhedron.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace am_mapping {

void Polyhedron::addHalfSpace(const Eigen::Vector3d& n, double d) {
  const double norm = n.norm();
  const int k = numFaces();
  A.conservativeResize(k + 1, Eigen::NoChange);
  b.conservativeResize(k + 1);
  A.row(k) = (n / norm).transpose();
  b(k) = d / norm;
}

double Polyhedron::maxViolation(const Eigen::Vector3d& p) const {
  if (numFaces() == 0) return -std::numeric_limits<double>::infinity();
  return (A * p - b).maxCoeff();
}

std::vector<Eigen::Vector3d> Polyhedron::vertices(double eps) const {
  std::vector<Eigen::Vector3d> out;
  const int n = numFaces();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Eigen::Matrix3d M;
        M.row(0) = A.row(i);
        M.row(1) = A.row(j);
        M.row(2) = A.row(k);
        if (std::abs(M.determinant()) < 1e-10) continue;  // parallel planes: no corner
        const Eigen::Vector3d v = M.inverse() * Eigen::Vector3d(b(i), b(j), b(k));
        if (maxViolation(v) > eps) continue;
        bool dup = false;
        for (const auto& u : out) dup = dup || (u - v).squaredNorm() < 1e-12;
        if (!dup) out.push_back(v);
      }
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> Polyhedron::faceLoops(double eps) const {
  const std::vector<Eigen::Vector3d> verts = vertices(eps);
  std::vector<std::vector<Eigen::Vector3d>> loops;
  for (int f = 0; f < numFaces(); ++f) {
    const Eigen::Vector3d n = A.row(f).transpose();
    std::vector<Eigen::Vector3d> on;
    for (const auto& v : verts)
      if (std::abs(n.dot(v) - b(f)) <= 1e3 * eps) on.push_back(v);
    if (on.size() < 3) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& v : on) c += v;
    c /= double(on.size());
    const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
    std::sort(on.begin(), on.end(), [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return std::atan2((p - c).dot(w), (p - c).dot(u)) < std::atan2((q - c).dot(w), (q - c).dot(u));
    });
    loops.push_back(std::move(on));
  }
  return loops;
}

Polyhedron Polyhedron::fromBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Polyhedron poly;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n(axis) = 1.0;
    poly.addHalfSpace(n, hi(axis));
    poly.addHalfSpace(-n, -lo(axis));
  }
  poly.seed = 0.5 * (lo + hi);
  return poly;
}

}  // namespace am_mapping
