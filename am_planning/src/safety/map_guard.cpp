#include "am_planning/safety/map_guard.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "am_planning/safety/trajectory_audit.h"

namespace am_planning {
namespace {

/// Quartic coefficients (value, rate r0 -> 0 with slope d0 at 0 and 0 at T) in tau.
Eigen::Matrix<double, 1, 5> toRest(double x0, double r0, double d0, double T) {
  // r(tau) = r0 (1 - 3 u^2 + 2 u^3) + d0 T (u - 2 u^2 + u^3), u = tau / T; x = x0 + integral.
  Eigen::Matrix<double, 1, 5> c;
  c << x0, r0, d0 / 2.0, -r0 / (T * T) - 2.0 * d0 / (3.0 * T), r0 / (2.0 * T * T * T) + d0 / (4.0 * T * T);
  return c;
}

}  // namespace

namespace {

using HullHits = std::function<bool(const std::vector<Eigen::Vector3d>&, Eigen::Vector3d*)>;

/// Samples up to this many dt apart where the hull moves slowly (a turn in place at 0.1 rad/s
/// moves no vertex 2 mm per 0.02 s: 800 samples for a quarter turn): 0.08 s at most, so a vertex
/// accelerating at 5 m/s^2 leaves the chord between two samples by < 4 mm.
constexpr int kMaxStride = 4;

double largestVertexMove(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double d2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d2 = std::max(d2, (a[i] - b[i]).squaredNorm());
  return std::sqrt(d2);
}

/// The first sample of `traj` in [t_from, t_to] whose world hull `hits` (it returns true and
/// sets *where), the cells or boxes it tests grown by `margin`: every dt, or up to kMaxStride dt
/// apart while no hull vertex moves more than margin / 2 between two samples (a contact between
/// two samples lies within that move of a sampled hull; margin 0: every dt). A hit after a
/// stride is looked for again every dt within it, so the time reported is the first sample
/// every dt would have found there. The hull's vertices are the same body points at every
/// sample (robotHullWorld).
MapCollision firstHit(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to, double dt,
                      double margin, const HullHits& hits) {
  const double max_move_m = 0.5 * margin;
  MapCollision out;
  t_from = std::max(0.0, t_from);
  t_to = std::min(t_to, traj.duration());
  auto hullAt = [&](double t) { return robotHullWorld(robot, traj.sample(robot, t)); };
  auto hitAt = [&](double t, const std::vector<Eigen::Vector3d>& hull) {
    if (!hits(hull, &out.voxel)) return false;
    out.collides = true;
    out.t = t;
    return true;
  };
  double t = t_from;
  std::vector<Eigen::Vector3d> hull = hullAt(t);
  if (hitAt(t, hull)) return out;
  int stride = 1;
  while (t < t_to) {
    std::vector<Eigen::Vector3d> next;
    double t_next = t;
    for (stride = max_move_m > 0.0 ? std::min(2 * stride, kMaxStride) : 1;; stride /= 2) {
      t_next = std::min(t + stride * dt, t_to);
      next = hullAt(t_next);
      if (stride == 1 || largestVertexMove(hull, next) <= max_move_m) break;
    }
    if (hits(next, &out.voxel)) {
      for (double t_fine = t + dt; t_fine < t_next - 1e-9; t_fine += dt)
        if (hitAt(t_fine, hullAt(t_fine))) return out;
      hitAt(t_next, next);
      return out;
    }
    hull = std::move(next);
    t = t_next;
  }
  return out;
}

}  // namespace

namespace {
/// True (and *where) when `hull` meets a cell of edge `res` among those its bounding box grown by
/// `margin` overlaps, for which cell(global index, &grow) says blocked; *grow: the margin it gets.
template <typename Cell>
bool hitsCell(const std::vector<Eigen::Vector3d>& hull, double res, double margin, const Cell& cell,
              Eigen::Vector3d* where) {
  Eigen::Vector3d lo = hull.front(), hi = hull.front();
  for (const auto& p : hull) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= margin;
  hi.array() += margin;
  const Eigen::Vector3i a = (lo / res).array().floor().cast<int>(), b = (hi / res).array().floor().cast<int>();
  for (int x = a.x(); x <= b.x(); ++x)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int z = a.z(); z <= b.z(); ++z) {
        const Eigen::Vector3i k(x, y, z);
        const Eigen::Vector3d c = (k.cast<double>().array() + 0.5) * res;
        double grow = margin;
        if (!cell(k, c, &grow)) continue;
        am_mapping::BoxObstacle box;
        box.min = c.array() - (0.5 * res + grow);
        box.max = c.array() + (0.5 * res + grow);
        if (hullIntersectsBox(hull, box)) {
          *where = c;
          return true;
        }
      }
  return false;
}
}  // namespace

MapCollision firstContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                          double resolution, const std::function<bool(const Eigen::Vector3d&)>& blocked, double dt,
                          double margin, const std::function<bool(const Eigen::Vector3d&)>& unmargined) {
  auto cell = [&](const Eigen::Vector3i&, const Eigen::Vector3d& c, double* grow) {
    if (!blocked(c)) return false;
    if (unmargined && unmargined(c)) *grow = 0.0;
    return true;
  };
  return firstHit(robot, traj, t_from, t_to, dt, margin,
                  [&](const std::vector<Eigen::Vector3d>& hull, Eigen::Vector3d* where) {
                    return hitsCell(hull, resolution, margin, cell, where);
                  });
}

MapCollision firstGridContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                              const am_mapping::VoxelGrid& grid, double dt, double margin) {
  // The cells read straight from the grid (no predicate calls, no division per cell).
  auto cell = [&grid](const Eigen::Vector3i& k, const Eigen::Vector3d&, double* grow) {
    const Eigen::Vector3i local = k - grid.offset;
    if (!grid.inside(local)) {
      *grow = 0.0;  // beyond the grid: blocked, not grown
      return true;
    }
    return grid.cells[std::size_t(grid.index(local))] != 0;
  };
  return firstHit(robot, traj, t_from, t_to, dt, margin,
                  [&](const std::vector<Eigen::Vector3d>& hull, Eigen::Vector3d* where) {
                    return hitsCell(hull, grid.resolution, margin, cell, where);
                  });
}

MapCollision firstMapCollision(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                               const am_mapping::OccupancyMap& map, double dt, double margin) {
  if (!map.exactGeometry())
    return firstContact(robot, traj, t_from, t_to, map.resolution(),
                        [&map](const Eigen::Vector3d& c) { return map.isOccupied(c); }, dt, margin);
  // Exact geometry (issue 19): the boxes themselves, each grown by the margin.
  return firstHit(robot, traj, t_from, t_to, dt, margin,
                  [&](const std::vector<Eigen::Vector3d>& hull, Eigen::Vector3d* where) {
    for (am_mapping::BoxObstacle box : map.boxes()) {
      box.min.array() -= margin;
      box.max.array() += margin;
      if (!hullIntersectsBox(hull, box)) continue;
      *where = box.closestPoint(hull.front());
      return true;
    }
    return false;
  });
}

CoupledTrajectory brakingTrajectory(const CoupledState& s, const DynamicLimits& limits) {
  // Lower bound: with a0 = 0 the cubic's peak deceleration is 1.5 |v0| / T, so no T below
  // 1.5 |v0| / a_max keeps it within a_max; the search below grows T from there until every
  // sample is within the limits. (An a0 that already decelerates must not lengthen the stop:
  // a longer stop runs past the end of a committed trajectory's own stopping tail.)
  double T = 0.2;
  for (int i = 0; i < 3; ++i) T = std::max(T, 1.5 * std::abs(s.velocity(i)) / limits.a_max(i));
  for (int iter = 0;; ++iter, T *= 1.05) {
    PolynomialSegment pos, yaw, jnt;
    pos.duration = yaw.duration = jnt.duration = T;
    pos.coeffs.resize(3, 5);
    for (int i = 0; i < 3; ++i) pos.coeffs.row(i) = toRest(s.position(i), s.velocity(i), s.acceleration(i), T);
    yaw.coeffs = toRest(s.yaw, s.yaw_rate, 0.0, T);
    jnt.coeffs.resize(s.joints.size(), 5);
    for (int j = 0; j < s.joints.size(); ++j) jnt.coeffs.row(j) = toRest(s.joints(j), s.joint_rates(j), 0.0, T);
    CoupledTrajectory traj;
    traj.position = PiecewisePolynomial({pos});
    traj.yaw = PiecewisePolynomial({yaw});
    traj.joints = PiecewisePolynomial({jnt});
    bool ok = true;
    for (int k = 0; k <= 50 && ok; ++k) {
      const double t = T * k / 50.0;
      const Eigen::Vector3d a = traj.position.evaluate(t, 2), v = traj.position.evaluate(t, 1);
      for (int i = 0; i < 3; ++i)
        ok = ok && std::abs(a(i)) <= std::max(limits.a_max(i), std::abs(s.acceleration(i))) + 1e-9 &&
             std::abs(v(i)) <= std::max(limits.v_max(i), std::abs(s.velocity(i))) + 1e-9;
    }
    if (ok || iter > 200) return traj;
  }
}

}  // namespace am_planning
