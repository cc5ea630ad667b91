// The exact audit: dense samples of a trajectory against limits, start, goal, and the true
// obstacle geometry (separating-axis test of the rotated hull against boxes and voxel cubes).
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/trajectory/motion_bound.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

namespace am_planning {

HullSeparation::HullSeparation(const std::vector<Eigen::Vector3d>& pts, double box_yaw)
    : R_W_Box_(Eigen::AngleAxisd(box_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix()) {
  const size_t n = pts.size();
  auto add = [&](const Eigen::Vector3d& a) {
    const double len = a.norm();
    if (len > 1e-12) axes_.push_back(a / len);
  };
  axes_.reserve(64);
  for (int a = 0; a < 3; ++a) add(R_W_Box_.col(a));
  // The hull's faces: planes through three points with every point on one side (brute force,
  // fine for the handful of hull points); their edges are the point pairs on some face.
  std::vector<char> edge(n * n, 0);
  bool flat = true;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d nrm = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        const double len = nrm.norm();
        if (len < 1e-12) continue;
        nrm /= len;
        bool above = false, below = false;
        for (size_t m = 0; m < n; ++m) {
          const double d = nrm.dot(pts[m] - pts[i]);
          above = above || d > 1e-9;
          below = below || d < -1e-9;
        }
        if (above || below) flat = false;
        if (above && below) continue;
        axes_.push_back(nrm);
        edge[i * n + j] = edge[j * n + k] = edge[i * n + k] = 1;
      }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector3d e = pts[j] - pts[i];
      if (!flat && !edge[i * n + j]) continue;
      for (int a = 0; a < 3; ++a) add(e.cross(R_W_Box_.col(a)));
      // A flat hull (a polygon) also needs the in-plane normals of its edges.
      if (flat)
        for (size_t k = 0; k < n; ++k) {
          const Eigen::Vector3d nrm = e.cross(pts[k] - pts[i]);
          if (nrm.norm() > 1e-12) add(nrm.cross(e));
        }
    }
  lo_.resize(axes_.size());
  hi_.resize(axes_.size());
  for (size_t k = 0; k < axes_.size(); ++k) {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : pts) {
      const double d = axes_[k].dot(p);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    lo_[k] = lo;
    hi_[k] = hi;
  }
}

double HullSeparation::separation(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double stop_above) const {
  if (axes_.empty()) return 1e300;
  double best = -1e300;
  for (size_t k = 0; k < axes_.size(); ++k) {
    const Eigen::Vector3d& u = axes_[k];
    const double c = u.dot(centre);
    const double r = half.x() * std::abs(u.dot(R_W_Box_.col(0))) + half.y() * std::abs(u.dot(R_W_Box_.col(1))) +
                     half.z() * std::abs(u.dot(R_W_Box_.col(2)));
    const double gap = std::max(lo_[k] - (c + r), (c - r) - hi_[k]);
    if (gap > best) {
      best = gap;
      if (best >= stop_above) return best;
    }
  }
  return best;
}

double hullBoxSeparation(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box) {
  if (points.empty()) return 1e300;
  return HullSeparation(points, box.yaw).separation(0.5 * (box.min + box.max), 0.5 * (box.max - box.min));
}

bool hullIntersectsBox(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box, double tol) {
  if (points.empty()) return false;
  return HullSeparation(points, box.yaw).separation(0.5 * (box.min + box.max), 0.5 * (box.max - box.min), -tol) < -tol;
}

std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const CoupledState& s) {
  std::vector<Eigen::Vector3d> w;
  for (const auto& v : robotHullVerticesBody(robot, s.joints)) w.push_back(s.position + s.R_W_B * v);
  return w;
}

namespace {

/// The separating axes of one sampled hull, built on first use per box orientation (yaw).
class HullAxesCache {
 public:
  explicit HullAxesCache(const std::vector<Eigen::Vector3d>& hull) : hull_(hull) {}
  const HullSeparation& forYaw(double yaw) {
    for (const auto& e : cache_)
      if (e.first == yaw) return e.second;
    cache_.emplace_back(yaw, HullSeparation(hull_, yaw));
    return cache_.back().second;
  }

 private:
  const std::vector<Eigen::Vector3d>& hull_;
  std::vector<std::pair<double, HullSeparation>> cache_;
};

/// Smallest separation of the hull from the occupied cells of `grid` when it is below
/// `bound` (else a value >= bound); *where gets the centre of the closest cell. Only cells
/// overlapping the hull's bounding box [lo, hi] grown by the bound can be closer, so only
/// those are visited, and the axis-aligned gap (a lower bound of the separation) rejects most.
double voxelSeparation(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, HullAxesCache* axes,
                       const am_mapping::VoxelGrid& grid, double bound, Eigen::Vector3d* where) {
  const double res = grid.resolution;
  Eigen::Vector3i a, b;
  for (int k = 0; k < 3; ++k) {
    a(k) = std::max(static_cast<int>(std::floor((lo(k) - bound) / res)) - grid.offset(k), 0);
    b(k) = std::min(static_cast<int>(std::floor((hi(k) + bound) / res)) - grid.offset(k), grid.size(k) - 1);
  }
  double best = bound;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * res);
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y) {
      const int64_t row = grid.index({0, y, z});
      for (int x = a.x(); x <= b.x(); ++x) {
        if (!grid.cells[static_cast<size_t>(row + x)]) continue;
        const Eigen::Vector3d c = grid.centre({x, y, z});
        const double aabb_gap = ((lo - c).cwiseMax(c - hi) - half).maxCoeff();
        if (aabb_gap >= best) continue;
        const double s = axes->forYaw(0.0).separation(c, half, best);
        if (s < best) {
          best = s;
          *where = c;
        }
      }
    }
  return best;
}

/// The gap between the hull and the box along the box's own three axes: a lower bound of
/// their separation, without building the hull's axes.
double boxAxesGap(const std::vector<Eigen::Vector3d>& hull, const am_mapping::BoxObstacle& box) {
  const Eigen::Vector3d c = 0.5 * (box.min + box.max), h = 0.5 * (box.max - box.min);
  const double cy = std::cos(box.yaw), sy = std::sin(box.yaw);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : hull) {
    const Eigen::Vector3d d = p - c;
    const Eigen::Vector3d q(cy * d.x() + sy * d.y(), -sy * d.x() + cy * d.y(), d.z());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (lo - h).cwiseMax(-h - hi).maxCoeff();
}

}  // namespace

double hullMapSeparation(const std::vector<Eigen::Vector3d>& points, const am_mapping::OccupancyMap& map, double bound,
                         Eigen::Vector3d* where) {
  if (points.empty()) return 1e300;
  Eigen::Vector3d lo = points.front(), hi = points.front(), at = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  HullAxesCache axes(points);
  const double sep = voxelSeparation(lo, hi, &axes, *map.occupancyGrid(), bound, &at);
  if (where) *where = at;
  return sep;
}

namespace {

/// The limit ratios of one sample (velocity, acceleration, yaw rate, joint rates and limits).
void auditLimits(const RobotConfig& robot, const DynamicLimits& L, const CoupledState& s, TrajectoryAudit* a) {
  for (int d = 0; d < 3; ++d) {
    a->max_velocity_ratio = std::max(a->max_velocity_ratio, std::abs(s.velocity(d)) / L.v_max(d));
    a->max_acceleration_ratio = std::max(a->max_acceleration_ratio, std::abs(s.acceleration(d)) / L.a_max(d));
  }
  a->max_yaw_rate_ratio = std::max(a->max_yaw_rate_ratio, std::abs(s.yaw_rate) / L.yaw_rate_max);
  for (int d = 0; d < robot.dof(); ++d) {
    const ChainJoint& joint = robot.arm.joints[static_cast<size_t>(d)];
    a->max_joint_rate_ratio = std::max(a->max_joint_rate_ratio, std::abs(s.joint_rates(d)) / L.joint_rate_max(d));
    a->max_joint_limit_excess =
        std::max({a->max_joint_limit_excess, s.joints(d) - joint.upper, joint.lower - s.joints(d)});
  }
}

/// The world hull of one sample, with its centroid, bounding box and bounding-sphere radius
/// (about the centroid), for the cheap lower bounds of its separations.
struct SampledHull {
  SampledHull(const RobotConfig& robot, const CoupledState& s)
      : points(robotHullWorld(robot, s)), centroid(Eigen::Vector3d::Zero()), lo(points.front()), hi(points.front()) {
    for (const auto& p : points) {
      centroid += p;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    centroid /= static_cast<double>(points.size());
    for (const auto& p : points) radius = std::max(radius, (p - centroid).norm());
  }
  const std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d centroid, lo, hi;
  double radius{0.0};
};

/// The hull of the sample at t against the exact boxes.
void auditBoxes(const std::vector<am_mapping::BoxObstacle>& boxes, const SampledHull& hull, HullAxesCache* axes,
                double t, TrajectoryAudit* a) {
  const double box_bound = std::max(a->min_box_separation_m, 1e-9);
  bool hit_box = false;
  for (const auto& b : boxes) {
    // The gap along the box's own axes is a lower bound of the separation measured below (they
    // are among its candidate axes), so skipping on it leaves the minimum exactly the smallest
    // separation over the instants, whatever order they are visited in. (A bounding-sphere
    // test bounds the distance instead, which the separation can undercut.)
    if (boxAxesGap(hull.points, b) >= box_bound) continue;
    const double sep = axes->forYaw(b.yaw).separation(0.5 * (b.min + b.max), 0.5 * (b.max - b.min), box_bound);
    if (sep < a->min_box_separation_m) {
      a->min_box_separation_m = sep;
      a->min_box_separation_t = t;
    }
    if (sep < 0.0) hit_box = true;
  }
  if (hit_box) {
    if (a->box_collisions == 0 || t < a->first_collision_t) a->first_collision_t = t;
    ++a->box_collisions;
  }
}

/// The hull of the sample at t against the occupied voxels of the map (`grid`, or its
/// `surface` cells while the hull centroid is free).
void auditVoxels(const am_mapping::OccupancyMap& map, const am_mapping::VoxelGrid& grid,
                 const am_mapping::VoxelGrid& surface, const SampledHull& hull, HullAxesCache* axes, double t,
                 TrajectoryAudit* a) {
  const double voxel_bound = std::max(a->min_voxel_separation_m, 1e-9);
  if (!(grid.numCells() > 0 && map.distanceLowerBound(hull.centroid) - hull.radius < voxel_bound)) return;
  Eigen::Vector3d where = Eigen::Vector3d::Zero();
  const bool centroid_free = !grid.blockedAt(hull.centroid);  // out of the grid counts as blocked
  const double sep = voxelSeparation(hull.lo, hull.hi, axes, centroid_free ? surface : grid, voxel_bound, &where);
  if (sep < a->min_voxel_separation_m) {
    a->min_voxel_separation_m = sep;
    a->min_voxel_separation_t = t;
    a->min_voxel_separation_at = where;
  }
  if (sep < 0.0) {
    if (a->voxel_collisions == 0 || t < a->first_voxel_collision_t) a->first_voxel_collision_t = t;
    ++a->voxel_collisions;
  }
}

/// Largest deviation of the state at t = 0 from the start state.
double startError(const CoupledState& s0, const StartState& st) {
  return std::max({(s0.position - st.position).cwiseAbs().maxCoeff(), (s0.velocity - st.velocity).cwiseAbs().maxCoeff(),
                   (s0.acceleration - st.acceleration).cwiseAbs().maxCoeff(), std::abs(s0.yaw - st.yaw),
                   std::abs(s0.yaw_rate - st.yaw_rate), (s0.joints - st.joints).cwiseAbs().maxCoeff(),
                   (s0.joint_rates - st.joint_rates).cwiseAbs().maxCoeff()});
}

/// Largest |v|, |a|, |yaw'|, |theta'| at T.
double endRate(const CoupledTrajectory& traj, double T) {
  // Rates at T from the last segment itself (evaluate() would return 0 past the end).
  double tau = 0.0;
  const int last = traj.position.locate(T, &tau);
  auto segRate = [&](const PiecewisePolynomial& p, int deriv) {
    const auto& c = p.segments()[last].coeffs;
    double m = 0.0;
    for (int d = 0; d < c.rows(); ++d) m = std::max(m, std::abs(evaluatePolynomial(c.row(d), tau, deriv)));
    return m;
  };
  return std::max({segRate(traj.position, 1), segRate(traj.position, 2), segRate(traj.yaw, 1), segRate(traj.joints, 1)});
}

/// The end-effector position and direction errors at T (state sT).
void auditGoal(const CoupledState& sT, const EeGoal& goal, TrajectoryAudit* a) {
  a->ee_position_error = (sT.ee_position - goal.position).norm();
  if (goal.mode == DirectionMode::kFixed) {
    const double c = std::clamp(sT.ee_direction.normalized().dot(goal.direction.normalized()), -1.0, 1.0);
    a->ee_direction_error_deg = std::acos(c) * 180.0 / M_PI;
  } else if (goal.mode == DirectionMode::kRange) {
    for (int c = 0; c < 3; ++c)
      a->ee_direction_range_excess = std::max({a->ee_direction_range_excess, sT.ee_direction(c) - goal.direction_max(c),
                                               goal.direction_min(c) - sT.ee_direction(c)});
  }
}

}  // namespace

namespace {

/// The samples of one audit: every instant k * dt (the last at T), visited one by one, or
/// (boxes only) in groups of kGroup + 1 instants ruled out from their middle one by a
/// MotionBound: no instant of a group can then lower a separation below the smallest seen
/// nor raise a limit ratio, so the result is that of visiting every instant.
class AuditSampler {
 public:
  static constexpr int kGroup = 8;

  AuditSampler(const RobotConfig& robot, const DynamicLimits& L, const CoupledTrajectory& traj, const AuditGeometry& geo,
               double dt, AuditSampling sampling, TrajectoryAudit* a)
      : robot_(robot), L_(L), traj_(traj), geo_(geo), a_(*a), sampling_(sampling), dt_(dt), T_(traj.duration()),
        steps_(std::max(1, static_cast<int>(std::ceil(T_ / dt - 1e-9)))),
        grid_(geo.map ? geo.map->occupancyGrid() : nullptr),
        // Surface cells suffice while the hull has a point in free space (occupancy_map.h); the
        // hull centroid's cell decides, and the full grid is searched when it is occupied.
        surface_(geo.map ? geo.map->surfaceGrid() : nullptr), hull_radius_(hullRadius(robot)), arm_reach_(armReach(robot)) {
    for (const auto& seg : traj.position.segments()) seg_end_.push_back((seg_end_.empty() ? 0.0 : seg_end_.back()) + seg.duration);
  }

  void run() {
    a_.samples = steps_ + 1;
    visited_.assign(static_cast<size_t>(steps_ + 1), 0);
    // Voxels have no cheap bound here: every instant is visited.
    if (sampling_ == AuditSampling::kEverySample || geo_.map || steps_ < 2 * kGroup) {
      for (int k = 0; k <= steps_; ++k) visit(k);
    } else {
      std::vector<GroupBound> bounds;
      for (int k0 = 0; k0 < steps_; k0 += kGroup) bounds.push_back(groupMiddle(k0, std::min(k0 + kGroup, steps_)));
      for (size_t g = 0; g < bounds.size(); ++g) {
        const int k0 = static_cast<int>(g) * kGroup, k1 = std::min(k0 + kGroup, steps_);
        if (ruledOut(bounds[g])) continue;
        for (int k = k0; k <= k1; ++k)
          if (!visited_[static_cast<size_t>(k)]) visit(k);
      }
    }
    Eigen::Vector3d prev = traj_.position.evaluate(0.0);
    for (int k = 0; k <= steps_; ++k) {
      const Eigen::Vector3d x = traj_.position.evaluate(time(k));
      a_.path_length += (x - prev).norm();
      prev = x;
    }
  }

 private:
  /// What a group can at most reach: the box-axes gap less the hull's travel, the limit ratios.
  struct GroupBound {
    bool bounded{false};
    double box_gap_lower{0.0};
    double velocity{0.0}, acceleration{0.0}, yaw_rate{0.0}, joint_rate{0.0}, joint_excess{0.0};
  };

  double time(int k) const { return std::min(T_, k * dt_); }

  /// Audits instant k; returns its world hull.
  std::vector<Eigen::Vector3d> visit(int k) {
    visited_[static_cast<size_t>(k)] = 1;
    const double t = time(k);
    const CoupledState s = traj_.sample(robot_, t);
    auditLimits(robot_, L_, s, &a_);
    const SampledHull hull(robot_, s);
    HullAxesCache axes(hull.points);
    // Only separations below the smallest seen so far (but at least 0, so that every sample
    // in contact is counted) matter: larger ones are cut short by cheap lower bounds first
    // (bounding sphere, box axes, the distance transform), exact axes only near the minimum.
    auditBoxes(geo_.boxes, hull, &axes, t, &a_);
    if (geo_.map) {
      const Eigen::Vector3d out = (geo_.map->boundsMin() - hull.lo).cwiseMax(hull.hi - geo_.map->boundsMax());
      a_.max_bounds_excess = std::max(a_.max_bounds_excess, out.maxCoeff());
    }
    if (grid_) auditVoxels(*geo_.map, *grid_, *surface_, hull, &axes, t, &a_);
    return hull.points;
  }

  /// Visits the middle instant of the group k0 .. k1 and bounds the group from it.
  GroupBound groupMiddle(int k0, int k1) {
    const int km = (k0 + k1) / 2;
    const std::vector<Eigen::Vector3d> hull = visit(km);
    GroupBound g;
    const double t0 = time(k0), t1 = time(k1), tm = time(km);
    const int seg = static_cast<int>(std::lower_bound(seg_end_.begin(), seg_end_.end(), tm) - seg_end_.begin());
    const double seg_start = seg == 0 ? 0.0 : seg_end_[static_cast<size_t>(seg) - 1];
    if (seg >= static_cast<int>(seg_end_.size()) || t0 < seg_start || t1 > seg_end_[static_cast<size_t>(seg)])
      return g;  // the group spans two polynomial pieces: visited in full
    const MotionBound m = boundMotion(polynomials(seg), tm - seg_start, std::max(tm - t0, t1 - tm),
                                      hull_radius_, arm_reach_);
    if (!m.bounded) return g;
    double gap = 1e300;
    for (const auto& b : geo_.boxes) gap = std::min(gap, boxAxesGap(hull, b));
    g.bounded = true;
    g.box_gap_lower = gap - m.hull_speed * std::max(tm - t0, t1 - tm);
    for (int d = 0; d < 3; ++d) {
      g.velocity = std::max(g.velocity, m.speed_max(d) / L_.v_max(d));
      g.acceleration = std::max(g.acceleration, m.accel_max(d) / L_.a_max(d));
    }
    g.yaw_rate = m.yaw_rate_max / L_.yaw_rate_max;
    g.joint_excess = -1e300;
    for (int d = 0; d < robot_.dof(); ++d) {
      const ChainJoint& joint = robot_.arm.joints[static_cast<size_t>(d)];
      g.joint_rate = std::max(g.joint_rate, m.joint_rate_max(d) / L_.joint_rate_max(d));
      g.joint_excess = std::max({g.joint_excess, m.joint_high(d) - joint.upper, joint.lower - m.joint_low(d)});
    }
    return g;
  }

  /// True when no instant of the group can change the result: every box's gap along its own
  /// axes (a lower bound of the separation the audit measures) stays at or above the smallest
  /// separation so far (and above 0), and no limit ratio can exceed its largest so far.
  bool ruledOut(const GroupBound& g) const {
    return g.bounded && g.box_gap_lower >= std::max(a_.min_box_separation_m, 1e-9) &&
           g.velocity <= a_.max_velocity_ratio && g.acceleration <= a_.max_acceleration_ratio &&
           g.yaw_rate <= a_.max_yaw_rate_ratio && g.joint_rate <= a_.max_joint_rate_ratio &&
           g.joint_excess <= a_.max_joint_limit_excess;
  }

  SegmentPolynomials polynomials(int seg) const {
    const auto view = [&](const PiecewisePolynomial& p, int d) {
      const Eigen::MatrixXd& c = p.segments()[static_cast<size_t>(seg)].coeffs;  // D x (degree + 1)
      return PolynomialView{c.data() + d, static_cast<int>(c.cols()), static_cast<int>(c.rows())};
    };
    SegmentPolynomials sp;
    for (int d = 0; d < 3; ++d) sp.position[d] = view(traj_.position, d);
    sp.yaw = view(traj_.yaw, 0);
    sp.num_joints = robot_.dof();
    for (int d = 0; d < sp.num_joints; ++d) sp.joints[d] = view(traj_.joints, d);
    return sp;
  }

  const RobotConfig& robot_;
  const DynamicLimits& L_;
  const CoupledTrajectory& traj_;
  const AuditGeometry& geo_;
  TrajectoryAudit& a_;
  const AuditSampling sampling_;
  const double dt_, T_;
  const int steps_;
  const std::shared_ptr<const am_mapping::VoxelGrid> grid_, surface_;
  const double hull_radius_, arm_reach_;  ///< m, MotionBound's (once per audit, not per group)
  std::vector<double> seg_end_;
  std::vector<char> visited_;
};

}  // namespace

TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& L, const PlanRequest& req,
                                const CoupledTrajectory& traj, const AuditGeometry& geo, double dt,
                                AuditSampling sampling) {
  TrajectoryAudit a;
  a.dt = dt;
  a.boxes_checked = static_cast<int>(geo.boxes.size());
  a.voxels_checked = geo.map != nullptr;
  AuditSampler(robot, L, traj, geo, dt, sampling, &a).run();
  const double T = traj.duration();
  a.start_error = startError(traj.sample(robot, 0.0), req.start);
  a.end_rate = endRate(traj, T);
  auditGoal(traj.sample(robot, T), req.goal, &a);
  return a;
}

TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& limits, const PlanRequest& request,
                                const CoupledTrajectory& traj, const std::vector<am_mapping::BoxObstacle>& boxes,
                                double dt) {
  AuditGeometry geo;
  geo.boxes = boxes;
  return auditTrajectory(robot, limits, request, traj, geo, dt);
}

std::string TrajectoryAudit::firstViolation(const AuditTolerances& tol) const {
  std::ostringstream w;
  w.precision(4);
  if (samples == 0) return "audit: nothing sampled";
  if (box_collisions > 0 || min_box_separation_m < tol.separation_m) {
    w << "audit: robot hull " << (min_box_separation_m < 0.0 ? "intersects an obstacle box by " : "within ")
      << std::abs(min_box_separation_m) << " m at t = " << min_box_separation_t << " s";
    if (box_collisions > 0) w << " (" << box_collisions << " of " << samples << " samples, first at t = " << first_collision_t << " s)";
    return w.str();
  }
  if (voxel_collisions > 0 || min_voxel_separation_m < tol.separation_m) {
    w << "audit: robot hull " << (min_voxel_separation_m < 0.0 ? "intersects an occupied voxel by " : "within ")
      << std::abs(min_voxel_separation_m) << " m at t = " << min_voxel_separation_t << " s (voxel centre ["
      << min_voxel_separation_at.x() << ", " << min_voxel_separation_at.y() << ", " << min_voxel_separation_at.z() << "])";
    if (voxel_collisions > 0) w << " (" << voxel_collisions << " of " << samples << " samples, first at t = " << first_voxel_collision_t << " s)";
    return w.str();
  }
  if (max_bounds_excess > 1e-6) {
    w << "audit: the robot hull leaves the map bounds by " << max_bounds_excess << " m";
    return w.str();
  }
  const struct {
    const char* name;
    double ratio;
  } limits[] = {{"velocity", max_velocity_ratio},
                {"acceleration", max_acceleration_ratio},
                {"yaw rate", max_yaw_rate_ratio},
                {"joint rate", max_joint_rate_ratio}};
  for (const auto& l : limits)
    if (l.ratio > 1.0 + tol.limit_ratio) {
      w << "audit: " << l.name << " reaches " << 100.0 * l.ratio << " % of its limit";
      return w.str();
    }
  if (max_joint_limit_excess > tol.joint_limit_rad) {
    w << "audit: a joint leaves its limits by " << max_joint_limit_excess << " rad";
    return w.str();
  }
  if (start_error > tol.start_error) {
    w << "audit: the trajectory starts " << start_error << " away from the start state";
    return w.str();
  }
  if (end_rate > tol.end_rate) {
    w << "audit: the trajectory does not end at rest (largest rate " << end_rate << ")";
    return w.str();
  }
  if (ee_position_error > tol.ee_position_m) {
    w << "audit: the end effector ends " << ee_position_error << " m from the goal";
    return w.str();
  }
  if (ee_direction_error_deg > tol.ee_direction_deg) {
    w << "audit: the end-effector direction ends " << ee_direction_error_deg << " deg from the goal direction";
    return w.str();
  }
  if (ee_direction_range_excess > tol.ee_range_excess) {
    w << "audit: the end-effector direction ends " << ee_direction_range_excess << " outside the goal range";
    return w.str();
  }
  return "";
}

}  // namespace am_planning
