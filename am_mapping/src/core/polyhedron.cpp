#include "am_mapping/polyhedron.h"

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
