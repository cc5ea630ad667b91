// Planner stage 1: the input checks. The planner config (validate), the robot config, the
// request (finite values, unit direction, start within the limits), the start (in the map, hull
// free of voxels, boxes and the map bounds) and the end-effector goal (in the map, not occupied).
// Also the status names (toString).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "planner_internal.h"

namespace am_planning {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kInvalidRequest: return "invalid_request";
    case PlanStatus::kGoalOutOfWorkspace: return "goal_out_of_workspace";
    case PlanStatus::kGoalInCollision: return "goal_in_collision";
    case PlanStatus::kStartInCollision: return "start_in_collision";
    case PlanStatus::kNoCorridor: return "no_corridor";
    case PlanStatus::kSolverFailure: return "solver_failure";
    case PlanStatus::kIterationLimit: return "iteration_limit";
    case PlanStatus::kTimeLimit: return "time_limit";
  }
  return "unknown";
}

std::string PlannerConfig::validate() const {
  std::ostringstream why;
  for (int d = 0; d < 3; ++d) {
    if (!(limits.v_max(d) > 0.0)) why << "limits.v_max[" << d << "] must be > 0 (got " << limits.v_max(d) << "); ";
    if (!(limits.a_max(d) > 0.0)) why << "limits.a_max[" << d << "] must be > 0 (got " << limits.a_max(d) << "); ";
  }
  if (!(limits.yaw_rate_max > 0.0)) why << "limits.yaw_rate_max must be > 0 (got " << limits.yaw_rate_max << "); ";
  if (limits.joint_rate_max.size() < 1) why << "limits.joint_rate_max must have one entry per joint; ";
  for (int d = 0; d < limits.joint_rate_max.size(); ++d)
    if (!(limits.joint_rate_max(d) > 0.0))
      why << "limits.joint_rate_max[" << d << "] must be > 0 (got " << limits.joint_rate_max(d) << "); ";
  const double w[5] = {weights.jerk, weights.yaw_rate, weights.joint_rate, weights.time, weights.heading};
  for (int k = 0; k < 5; ++k)
    if (!(w[k] >= 0.0) || !std::isfinite(w[k])) why << "weights[" << k << "] must be >= 0 (got " << w[k] << "); ";
  // Without a time penalty the optimum runs off to T -> infinity (paper Table III).
  if (!(weights.time > 0.0)) why << "weights[3] (time) must be > 0 (got " << weights.time << "); ";
  if (!(sphere_radius > 0.0)) why << "sphere_radius must be > 0 (got " << sphere_radius << "); ";
  if (!(safety_margin >= 0.0)) why << "safety_margin must be >= 0 (got " << safety_margin << "); ";
  if (!(audit.separation_m >= 0.0 && audit.separation_m < TrajectoryAudit::kSeparationCap))
    why << "audit.separation_m must be in [0, " << TrajectoryAudit::kSeparationCap << ") m (got " << audit.separation_m << "); ";
  for (double tol : {audit.limit_ratio, audit.joint_limit_rad, audit.start_error, audit.end_rate, audit.ee_position_m,
                     audit.ee_direction_deg, audit.ee_range_excess})
    if (!(tol >= 0.0 && std::isfinite(tol))) why << "audit tolerances must be finite and >= 0 (got " << tol << "); ";
  auto odd = [&](int deg, const char* name, int min_deg) {
    if (deg < min_deg || deg % 2 == 0) why << name << " must be odd and >= " << min_deg << " (got " << deg << "); ";
  };
  odd(position_degree, "position_degree", 5);
  odd(yaw_degree, "yaw_degree", 3);
  odd(joint_degree, "joint_degree", 3);
  if (max_iterations < 1) why << "max_iterations must be >= 1 (got " << max_iterations << "); ";
  if (!(max_solve_time_s > 0.0)) why << "max_solve_time_s must be > 0 (got " << max_solve_time_s << "); ";
  if (!(min_search_clearance >= 0.0)) why << "min_search_clearance must be >= 0 (got " << min_search_clearance << "); ";
  if (max_extra_segments < 0) why << "max_extra_segments must be >= 0 (got " << max_extra_segments << "); ";
  if (window_segments != 0 && window_segments < 2)
    why << "window_segments must be 0 (off) or >= 2 (got " << window_segments << "); ";
  if (window_segments >= 2 && (window_commit < 1 || window_commit >= window_segments))
    why << "window_commit must be in [1, window_segments - 1] (got " << window_commit << " with window_segments "
        << window_segments << "); ";
  return why.str();
}

namespace detail {

std::string vecStr(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

PlanStatus PlanRun::checkInputs(std::string* why) const {
  const auto refuse = [why](PlanStatus s, const std::string& reason) {
    *why = reason;
    return s;
  };
  const std::string cfg_err = cfg_.validate();
  if (!cfg_err.empty()) return refuse(PlanStatus::kInvalidRequest, "planner config: " + cfg_err);
  const std::string rob_err = robot_.validate();
  if (!rob_err.empty()) return refuse(PlanStatus::kInvalidRequest, "robot config: " + rob_err);
  const std::string req_err = checkRequest();
  if (!req_err.empty()) return refuse(PlanStatus::kInvalidRequest, req_err);
  const StartState& st = req_.start;
  if (!map_.inBounds(st.position))
    return refuse(PlanStatus::kStartInCollision, "start " + vecStr(st.position) + " is outside the map");
  {
    const Eigen::Matrix3d R0 = attitudeFromFlatOutputs(st.acceleration, st.yaw);
    // The whole start hull must lie in the map bounds: nothing outside them is mapped, and
    // no corridor polyhedron (clipped to the bounds) can hold it.
    double out = 0.0;
    Eigen::Vector3d worst = st.position;
    for (const auto& v : robotHullVerticesBody(robot_, st.joints)) {
      const Eigen::Vector3d p = st.position + R0 * v;
      const double o = std::max((map_.boundsMin() - p).maxCoeff(), (p - map_.boundsMax()).maxCoeff());
      if (o > out) {
        out = o;
        worst = p;
      }
    }
    if (out > 0.0) {
      std::ostringstream w;
      w.precision(3);
      w << "the robot hull at the start leaves the map bounds by " << out << " m (hull point " << vecStr(worst)
        << ", bounds " << vecStr(map_.boundsMin()) << " .. " << vecStr(map_.boundsMax()) << ")";
      return refuse(PlanStatus::kStartInCollision, w.str());
    }
    // Exact: the rotated start hull against the voxel cubes (and the boxes themselves).
    std::vector<Eigen::Vector3d> hull0;
    for (const auto& v : robotHullVerticesBody(robot_, st.joints)) hull0.push_back(st.position + R0 * v);
    Eigen::Vector3d hit;
    // (Exact geometry: the boxes below are the truth, their voxels only its conservative picture.)
    const double sep0 = map_.exactGeometry() ? 1.0 : hullMapSeparation(hull0, map_, 1e-9, &hit);
    if (sep0 < 0.0) {
      std::ostringstream w;
      w.precision(3);
      w << "robot hull at the start meets the occupied voxel at " << vecStr(hit) << " (depth " << -sep0 << " m)";
      return refuse(PlanStatus::kStartInCollision, w.str());
    }
    for (const auto& b : map_.boxes())
      if (hullBoxSeparation(hull0, b) < 0.0)
        return refuse(PlanStatus::kStartInCollision, "robot hull at the start meets the obstacle box " + vecStr(b.min) + " .. " +
                                                         vecStr(b.max));
    if (cfg_.envelope == Envelope::kSphere && obstacleDistance(map_, st.position, cfg_.sphere_radius + 0.5) < cfg_.sphere_radius)
      return refuse(PlanStatus::kStartInCollision, "the sphere envelope (radius " + std::to_string(cfg_.sphere_radius) +
                                                       " m) at the start meets an obstacle");
  }
  if (!map_.inBounds(req_.goal.position))
    return refuse(PlanStatus::kGoalOutOfWorkspace, "end-effector goal " + vecStr(req_.goal.position) + " is outside the map");
  if (occupiedAt(map_, req_.goal.position))
    return refuse(PlanStatus::kGoalInCollision, "end-effector goal " + vecStr(req_.goal.position) + " is inside an obstacle");
  return PlanStatus::kSuccess;
}

std::string PlanRun::checkRequest() const {
  const StartState& s = req_.start;
  const EeGoal& g = req_.goal;
  if (!finite(s.position) || !finite(s.velocity) || !finite(s.acceleration) || !std::isfinite(s.yaw) ||
      !std::isfinite(s.yaw_rate) || !finite(s.joints) || !finite(s.joint_rates))
    return "start state has a non-finite value";
  if (!finite(g.position)) return "goal position has a non-finite value";
  if (g.mode == DirectionMode::kFixed && std::abs(g.direction.norm() - 1.0) > 1e-3)
    return "goal direction must be a unit vector (norm " + std::to_string(g.direction.norm()) + ")";
  if (g.mode == DirectionMode::kRange)
    for (int c = 0; c < 3; ++c)
      if (!(g.direction_min(c) <= g.direction_max(c)))
        return "goal direction range: min[" + std::to_string(c) + "] > max[" + std::to_string(c) + "]";
  const int dof = robot_.dof();
  if (s.joints.size() != dof || s.joint_rates.size() != dof)
    return "the start state has " + std::to_string(s.joints.size()) + " joint angles and " +
           std::to_string(s.joint_rates.size()) + " joint rates; the arm has " + std::to_string(dof) + " joints";
  if (cfg_.limits.joint_rate_max.size() != dof)
    return "limits.joint_rate_max has " + std::to_string(cfg_.limits.joint_rate_max.size()) + " entries; the arm has " +
           std::to_string(dof) + " joints";
  const JointVector jmin = robot_.jointMin(), jmax = robot_.jointMax();
  for (int d = 0; d < dof; ++d)
    if (s.joints(d) < jmin(d) - 1e-9 || s.joints(d) > jmax(d) + 1e-9)
      return "start joint " + std::to_string(d + 1) + " = " + std::to_string(s.joints(d)) + " rad is outside its limits";
  for (int d = 0; d < 3; ++d)
    if (std::abs(s.velocity(d)) > cfg_.limits.v_max(d) * 1.001 || std::abs(s.acceleration(d)) > cfg_.limits.a_max(d) * 1.001)
      return "start velocity/acceleration exceeds the limits";
  return "";
}

}  // namespace detail
}  // namespace am_planning
