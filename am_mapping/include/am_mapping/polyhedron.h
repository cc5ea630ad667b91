// Convex polyhedra {v | A v <= b} and corridors of them. ROS-free; Eigen only.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace am_mapping {

/// A closed convex polyhedron {v in R^3 | A v <= b}, in the map frame.
/// Units: metres. Every row of A is a unit outward normal, so A v - b is the
/// signed distance (m) of v to each face plane (positive = outside that face).
struct Polyhedron {
  Eigen::Matrix<double, Eigen::Dynamic, 3> A;  ///< unit outward face normals, one per row
  Eigen::VectorXd b;                           ///< plane offsets (m)
  Eigen::Vector3d seed{Eigen::Vector3d::Zero()};  ///< a point well inside (m), e.g. the path point it grew from

  int numFaces() const { return static_cast<int>(b.size()); }

  /// Adds the half space n . v <= d; n need not be unit length (it is normalised).
  void addHalfSpace(const Eigen::Vector3d& n, double d);

  /// Largest signed face distance of p (m): <= 0 inside, > 0 outside.
  double maxViolation(const Eigen::Vector3d& p) const;

  /// True when p lies inside with margin: A p <= b - margin.
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const { return maxViolation(p) <= -margin; }

  /// Corner points (m) of the bounded polyhedron: every intersection of three face planes
  /// that satisfies all faces within `eps`. O(faces^4); meant for display and tests.
  std::vector<Eigen::Vector3d> vertices(double eps = 1e-7) const;

  /// Per face with a non-degenerate area: its vertices ordered counter-clockwise as seen
  /// from outside (around the outward normal). For display (faces and edges).
  std::vector<std::vector<Eigen::Vector3d>> faceLoops(double eps = 1e-7) const;

  /// Axis-aligned box [lo, hi] as a polyhedron with 6 faces.
  static Polyhedron fromBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
};

/// A safe flight corridor: consecutive polyhedra overlap with a non-empty interior.
using Corridor = std::vector<Polyhedron>;

}  // namespace am_mapping
