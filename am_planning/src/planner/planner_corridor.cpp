// Planner stage 3: the corridor. The request from the body start to the body goal (keeping the
// start and goal hulls, and along a moving start the predicted hulls, inside), tried at the
// search clearances from generous to tight (planner_clearance.cpp), the corridor status mapped
// to a plan status, and the interior waypoints inside the overlaps of consecutive polyhedra.
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "planner_internal.h"

namespace am_planning::detail {

namespace {

/// Chebyshev-like centre of the overlap of two polyhedra, pulled towards p_ref: maximise the
/// inscribed radius t (capped, so that big overlaps do not drag the point far off the path).
/// With `shape` (offsets from the point, m), the shape placed at the point must fit with
/// clearance t instead (each face's right-hand side is reduced by the shape's support along
/// it). `t_out`, when given, receives the t reached (< 0: the shape does not fit anywhere).
Eigen::Vector3d overlapPoint(const am_mapping::Polyhedron& a, const am_mapping::Polyhedron& b, const Eigen::Vector3d& p_ref,
                             double t_cap, const std::vector<Eigen::Vector3d>& shape = {}, double* t_out = nullptr) {
  struct Data {
    Eigen::Matrix<double, Eigen::Dynamic, 3> A;
    Eigen::VectorXd b;
    Eigen::Vector3d ref;
  } d;
  d.A.resize(a.numFaces() + b.numFaces(), 3);
  d.A << a.A, b.A;
  d.b.resize(d.A.rows());
  d.b << a.b, b.b;
  for (int r = 0; r < d.A.rows() && !shape.empty(); ++r) {
    double support = -1e300;
    for (const auto& o : shape) support = std::max(support, d.A.row(r).dot(o));
    d.b(r) -= support;
  }
  d.ref = p_ref;
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 4);
  auto f = [](unsigned, const double* x, double* g, void* data) -> double {
    const auto* dd = static_cast<const Data*>(data);
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    const double w = 0.05;
    if (g) {
      for (int i = 0; i < 3; ++i) g[i] = 2.0 * w * (p(i) - dd->ref(i));
      g[3] = -1.0;
    }
    return -x[3] + w * (p - dd->ref).squaredNorm();
  };
  auto c = [](unsigned m, double* res, unsigned, const double* x, double* g, void* data) {
    const auto* dd = static_cast<const Data*>(data);
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    for (unsigned r = 0; r < m; ++r) {
      res[r] = dd->A.row(r).dot(p) + x[3] - dd->b(r);
      if (g) {
        for (int i = 0; i < 3; ++i) g[r * 4 + i] = dd->A(r, i);
        g[r * 4 + 3] = 1.0;
      }
    }
  };
  nlopt_set_min_objective(opt, f, &d);
  std::vector<double> tol(d.b.size(), 1e-9);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(d.b.size()), c, &d, tol.data());
  const double lb[4] = {-1e4, -1e4, -1e4, -10.0}, ub[4] = {1e4, 1e4, 1e4, t_cap};
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_maxeval(opt, 200);
  nlopt_set_xtol_rel(opt, 1e-6);
  double x[4] = {p_ref.x(), p_ref.y(), p_ref.z(), 0.0};
  double fv;
  nlopt_optimize(opt, x, &fv);
  nlopt_destroy(opt);
  // The clearance actually met at the point (unit normals; SLSQP may stop short of its t).
  if (t_out) *t_out = (d.b - d.A * Eigen::Vector3d(x[0], x[1], x[2])).minCoeff();
  const Eigen::Vector3d p(x[0], x[1], x[2]);
  if (!p.allFinite()) return p_ref;
  return p;
}

/// The pre-approach of a goal with a direction: the end hull moved back along the approach
/// axis (the EE direction at the end pose) by the longest of a few distances over which the
/// straight move keeps every hull probe out of occupied voxels and inside the map. Its hull
/// points, added to the goal keep points, make the last polyhedron hold the whole straight
/// approach (it is convex), so the arm can enter a recess along the direction. Empty when no
/// such move is free (e.g. a goal with a wall behind the robot).
std::vector<Eigen::Vector3d> preApproachPoints(const RobotConfig& robot, const am_mapping::OccupancyMap& map,
                                               const Eigen::Vector3d& body, double yaw, const JointVector& theta) {
  const Eigen::Matrix3d R = rotZ(yaw);
  const Eigen::Vector3d a = R * armForwardKinematics(robot, theta).approach;
  const double res = map.resolution();
  for (double len : {0.6, 0.4, 0.25}) {
    bool free = true;
    for (double d = 0.0; d <= len + 1e-9 && free; d += 0.5 * res) {
      const std::vector<Eigen::Vector3d> vertices = robotHullVerticesBody(robot, theta);
      Eigen::Vector3d hit;
      free = std::all_of(vertices.begin(), vertices.end(),
                         [&](const Eigen::Vector3d& v) { return map.inBounds(body - d * a + R * v); }) &&
             !hullMeetsObstacle(map, robot, body - d * a, R, theta, &hit);
    }
    if (!free) continue;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& v : robotHullVerticesBody(robot, theta)) pts.push_back(body - len * a + R * v);
    return pts;
  }
  return {};
}

/// The level hull at `theta` swept over every yaw, grown by `margin`: each hull vertex at
/// horizontal radius rho becomes a ring of 12 points at radius (rho + margin) / cos(15 deg)
/// (the 12-gon then circumscribes the vertex's circle) at its height +- margin. Offsets from
/// the multirotor position, world axes (one of CorridorRequest::path_shapes).
std::vector<Eigen::Vector3d> yawSweptHull(const RobotConfig& robot, const JointVector& theta, double margin) {
  constexpr int kRing = 12;
  const double scale = 1.0 / std::cos(M_PI / kRing);
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : robotHullVerticesBody(robot, theta)) {
    const double rho = (v.head<2>().norm() + margin) * scale;
    for (const double dz : {-margin, margin}) {
      for (int k = 0; k < kRing; ++k) {
        const double a = 2.0 * M_PI * k / kRing;
        out.emplace_back(rho * std::cos(a), rho * std::sin(a), v.z() + dz);
      }
      if (margin == 0.0) break;
    }
  }
  return out;
}

/// Junctions of `c` where the level hull at `theta` fits the overlap of the two polyhedra at
/// none of 8 yaws (with `margin` to spare): overlaps too thin for the robot to cross, though
/// the path passes.
int thinJunctions(const RobotConfig& robot, const am_mapping::CorridorResult& c, const JointVector& theta, double margin) {
  const std::vector<Eigen::Vector3d> hull = robotHullVerticesBody(robot, theta);
  int thin = 0;
  for (size_t j = 0; j + 1 < c.polyhedra.size(); ++j) {
    const Eigen::Vector3d ref = j < c.junctions.size() ? c.junctions[j] : c.polyhedra[j].seed;
    bool fits = false;
    // The hull is symmetric under half turns but for the arm: 8 yaws over a full turn.
    for (int k = 0; k < 8 && !fits; ++k) {
      std::vector<Eigen::Vector3d> shape;
      for (const auto& v : hull) shape.push_back(rotZ(k * M_PI / 4) * v);
      double t = -1.0;
      overlapPoint(c.polyhedra[j], c.polyhedra[j + 1], ref, margin, shape, &t);
      fits = t >= margin - 1e-6;
    }
    thin += fits ? 0 : 1;
  }
  return thin;
}

/// The shapes a corridor is grown again with when one of its overlaps is too thin for the
/// hull at the start joints (see buildCorridor): the hull swept over every yaw, grown by
/// `hull_margin`, then the hull at the start yaw and turned by 45 deg.
std::vector<std::vector<Eigen::Vector3d>> regrowShapes(const RobotConfig& robot, const StartState& st, double hull_margin) {
  std::vector<std::vector<Eigen::Vector3d>> shapes;
  shapes.push_back(yawSweptHull(robot, st.joints, hull_margin));
  for (const double yaw : {st.yaw, st.yaw + M_PI / 4}) {
    shapes.emplace_back();
    for (const auto& v : robotHullVerticesBody(robot, st.joints)) shapes.back().push_back(rotZ(yaw) * v);
  }
  return shapes;
}

/// `base` with the hulls along a moving start's current motion (0.15-0.45 s ahead, while in
/// the map) added to the start keep points.
am_mapping::CorridorRequest predictedStartRequest(const RobotConfig& robot, const am_mapping::OccupancyMap& map,
                                                  const StartState& st, const am_mapping::CorridorRequest& base) {
  am_mapping::CorridorRequest q = base;
  const Eigen::Matrix3d R0 = attitudeFromFlatOutputs(st.acceleration, st.yaw);
  for (double tau : {0.15, 0.3, 0.45}) {
    const Eigen::Vector3d p = st.position + st.velocity * tau + 0.5 * st.acceleration * tau * tau;
    if (!map.inBounds(p)) break;
    const JointVector th = (st.joints + st.joint_rates * tau).cwiseMax(robot.jointMin()).cwiseMin(robot.jointMax());
    for (const auto& v : robotHullVerticesBody(robot, th)) q.start_keep_points.push_back(p + R0 * v);
  }
  return q;
}

}  // namespace

PlanStatus PlanRun::buildCorridor(const EndChoice& end, std::string* why) {
  const StartState& st = req_.start;
  const std::vector<am_mapping::CorridorRequest> requests = corridorRequests(end);
  // When an overlap of the corridor is too thin for the hull (at the start joints, with the
  // NLP's margins) at any yaw, the corridor is grown again with polyhedra that hold the hull
  // all along their segments where it fits: at any yaw, else at the start yaw, else turned by
  // 45 deg (the rotor tips then point elsewhere). The hull envelope only: the sphere baseline
  // keeps the paper's corridor.
  const double hull_margin = cfg_.safety_margin + NlpSetup().sample_margin;
  std::vector<std::vector<Eigen::Vector3d>> robot_shapes;
  if (cfg_.envelope == Envelope::kPolyhedron) robot_shapes = regrowShapes(robot_, st, hull_margin);
  const auto t_c = Clock::now();
  // Search clearances from generous to tight (searchClearances()): a tighter search admits
  // narrower openings, the polyhedra then decide whether the hull fits.
  const std::vector<double> clearances = searchClearances(robot_, cfg_, st.joints, map_.resolution());
  for (const double clearance : clearances) {
    const auto builder = builders_->get(clearance);
    ++result_.stats.corridor_attempts;
    result_.stats.search_clearance_m = clearance;
    const am_mapping::CorridorRequest used = buildFirstCorridor(*builder, requests);
    if (result_.corridor.ok() && !robot_shapes.empty()) regrowThinCorridor(*builder, used, robot_shapes, hull_margin);
    const auto cs = result_.corridor.status;
    // Only what a tighter search can change is retried (not bounds, time-outs, the time cap).
    if (result_.corridor.ok() || cs == am_mapping::CorridorStatus::kTimeout || cs == am_mapping::CorridorStatus::kStartOutOfBounds ||
        cs == am_mapping::CorridorStatus::kGoalOutOfBounds || remaining() <= 0.0)
      break;
  }
  result_.stats.corridor_time_ms = msSince(t_c);
  if (!result_.corridor.ok()) return corridorFailure(clearances, why);
  return PlanStatus::kSuccess;
}

std::vector<am_mapping::CorridorRequest> PlanRun::corridorRequests(const EndChoice& end) const {
  const StartState& st = req_.start;
  // Corridor from the body start to the body goal; keep the start and goal hulls inside.
  am_mapping::CorridorRequest creq;
  creq.start = st.position;
  creq.goal = end.body_goal;
  const Eigen::Matrix3d R0 = attitudeFromFlatOutputs(st.acceleration, st.yaw);
  for (const auto& v : robotHullVerticesBody(robot_, st.joints)) creq.start_keep_points.push_back(st.position + R0 * v);
  creq.goal_keep_points = goalKeepPoints(end.body_goal, end.yaw, end.theta);
  // With a direction goal, first with the pre-approach in the last polyhedron (see
  // preApproachPoints), then, if that polyhedron cannot be grown, without it. The hull
  // envelope only: the sphere baseline keeps the paper's corridor.
  std::vector<am_mapping::CorridorRequest> requests;
  if (req_.goal.mode != DirectionMode::kNone && cfg_.envelope == Envelope::kPolyhedron) {
    const std::vector<Eigen::Vector3d> pre = preApproachPoints(robot_, map_, end.body_goal, end.yaw, end.theta);
    if (!pre.empty()) {
      requests.push_back(creq);
      requests.back().goal_keep_points.insert(requests.back().goal_keep_points.end(), pre.begin(), pre.end());
    }
  }
  requests.push_back(creq);
  return requests;
}

am_mapping::CorridorRequest PlanRun::buildFirstCorridor(const am_mapping::CorridorBuilder& builder,
                                                        const std::vector<am_mapping::CorridorRequest>& requests) {
  const StartState& st = req_.start;
  // A moving start (in-flight replan): the first polyhedron must also hold where the robot
  // is about to be, or its faces may touch the start hull on the side it is moving to,
  // leaving SLSQP no feasible way to continue the motion. Keep the hull along the current
  // motion (0.15-0.45 s ahead) in the first polyhedron too; planes are still placed only at
  // obstacle voxels, so this never admits an obstacle. Without these points if that fails.
  am_mapping::CorridorRequest used;  // the request result_.corridor was built from
  for (const am_mapping::CorridorRequest& base : requests) {
    bool predicted = false;
    if (st.velocity.norm() > 1e-3) {
      const am_mapping::CorridorRequest q = predictedStartRequest(robot_, map_, st, base);
      result_.corridor = builder.build(map_, q);
      predicted = result_.corridor.ok();
      if (predicted) used = q;
    }
    if (!predicted) {
      result_.corridor = builder.build(map_, base);
      used = base;
    }
    if (result_.corridor.status != am_mapping::CorridorStatus::kDecompositionFailed) break;
  }
  return used;
}

void PlanRun::regrowThinCorridor(const am_mapping::CorridorBuilder& builder, am_mapping::CorridorRequest used,
                                 const std::vector<std::vector<Eigen::Vector3d>>& shapes, double hull_margin) {
  const JointVector& joints = req_.start.joints;
  const int thin = thinJunctions(robot_, result_.corridor, joints, hull_margin);
  if (thin <= 0 || remaining() <= 0.0) return;
  used.path_shapes = shapes;
  am_mapping::CorridorResult grown = builder.build(map_, used);
  if (grown.ok() && thinJunctions(robot_, grown, joints, hull_margin) < thin) {
    result_.corridor = std::move(grown);
    result_.stats.corridor_regrown = true;
  }
}

PlanStatus PlanRun::corridorFailure(const std::vector<double>& clearances, std::string* why) const {
  const auto cs = result_.corridor.status;
  const PlanStatus ps = cs == am_mapping::CorridorStatus::kStartOccupied   ? PlanStatus::kStartInCollision
                        : cs == am_mapping::CorridorStatus::kGoalOccupied  ? PlanStatus::kGoalInCollision
                        : cs == am_mapping::CorridorStatus::kTimeout        ? PlanStatus::kTimeLimit
                                                                            : PlanStatus::kNoCorridor;
  std::string tried;
  if (result_.stats.corridor_attempts > 1) {
    std::ostringstream w;
    w.precision(3);
    w << " (search clearances tried: " << clearances.front() << " .. " << result_.stats.search_clearance_m << " m)";
    tried = w.str();
  }
  *why = std::string("corridor: ") + am_mapping::toString(cs) + ": " + result_.corridor.reason + tried;
  return ps;
}

std::vector<Eigen::Vector3d> PlanRun::wayPoints(const std::vector<am_mapping::Polyhedron>& polys) const {
  // Interior waypoints: inside the overlap of consecutive polyhedra, near the path.
  std::vector<Eigen::Vector3d> wps;
  const auto& path = result_.corridor.path;
  for (size_t j = 0; j + 1 < polys.size(); ++j) {
    Eigen::Vector3d ref = 0.5 * (polys[j].seed + polys[j + 1].seed);
    if (result_.corridor.junctions.size() == polys.size() - 1) ref = result_.corridor.junctions[j];
    else if (path.size() == polys.size() + 1) ref = path[j + 1];
    wps.push_back(overlapPoint(polys[j], polys[j + 1], ref, 0.7));
  }
  return wps;
}

}  // namespace am_planning::detail
