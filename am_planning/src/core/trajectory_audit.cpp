#include "am_planning/trajectory_audit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace am_planning {

bool hullIntersectsBox(const std::vector<Eigen::Vector3d>& points, const am_mapping::BoxObstacle& box, double tol) {
  if (points.empty()) return false;
  const Eigen::Vector3d c = 0.5 * (box.min + box.max);
  const Eigen::Vector3d h = 0.5 * (box.max - box.min);
  const Eigen::Matrix3d Rt = Eigen::AngleAxisd(-box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> q;
  q.reserve(points.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    q.push_back(Rt * (p - c));
    centroid += q.back();
  }
  centroid /= static_cast<double>(q.size());
  double rad = 0.0;
  for (const auto& p : q) rad = std::max(rad, (p - centroid).norm());
  if (centroid.norm() > rad + h.norm() + tol) return false;  // bounding spheres apart

  auto separates = [&](const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (n < 1e-12) return false;
    const Eigen::Vector3d u = axis / n;
    double lo = 1e300, hi = -1e300;
    for (const auto& p : q) {
      const double d = u.dot(p);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double r = h.cwiseProduct(u.cwiseAbs()).sum();
    return lo >= r - tol || hi <= -r + tol;
  };
  for (int a = 0; a < 3; ++a)
    if (separates(Eigen::Vector3d::Unit(a))) return false;
  const size_t n = q.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector3d e = q[j] - q[i];
      for (int a = 0; a < 3; ++a)
        if (separates(e.cross(Eigen::Vector3d::Unit(a)))) return false;
      for (size_t k = j + 1; k < n; ++k)
        if (separates(e.cross(q[k] - q[i]))) return false;
    }
  // Degenerate (flat) hulls: their in-plane edge normals are covered by the pair x box-edge
  // axes only partly; add pair x pair-plane normals so a flat hull is handled too.
  if (n >= 3)
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j)
        for (size_t k = j + 1; k < n; ++k) {
          const Eigen::Vector3d nrm = (q[j] - q[i]).cross(q[k] - q[i]);
          if (nrm.norm() < 1e-12) continue;
          if (separates(nrm.cross(q[j] - q[i]))) return false;
        }
  return true;
}

std::vector<Eigen::Vector3d> robotHullWorld(const RobotConfig& robot, const CoupledState& s) {
  std::vector<Eigen::Vector3d> w;
  for (const auto& v : robotHullVerticesBody(robot, s.joints)) w.push_back(s.position + s.R_W_B * v);
  return w;
}

TrajectoryAudit auditTrajectory(const RobotConfig& robot, const DynamicLimits& L, const PlanRequest& req,
                                const CoupledTrajectory& traj, const std::vector<am_mapping::BoxObstacle>& boxes,
                                double dt) {
  TrajectoryAudit a;
  const double T = traj.duration();
  const int steps = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  Eigen::Vector3d prev = traj.sample(robot, 0.0).position;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(T, k * dt);
    const CoupledState s = traj.sample(robot, t);
    ++a.samples;
    for (int d = 0; d < 3; ++d) {
      a.max_velocity_ratio = std::max(a.max_velocity_ratio, std::abs(s.velocity(d)) / L.v_max(d));
      a.max_acceleration_ratio = std::max(a.max_acceleration_ratio, std::abs(s.acceleration(d)) / L.a_max(d));
    }
    a.max_yaw_rate_ratio = std::max(a.max_yaw_rate_ratio, std::abs(s.yaw_rate) / L.yaw_rate_max);
    for (int d = 0; d < 2; ++d) {
      a.max_joint_rate_ratio = std::max(a.max_joint_rate_ratio, std::abs(s.joint_rates(d)) / L.joint_rate_max(d));
      a.max_joint_limit_excess = std::max({a.max_joint_limit_excess, s.joints(d) - robot.joint_max(d),
                                           robot.joint_min(d) - s.joints(d)});
    }
    a.path_length += (s.position - prev).norm();
    prev = s.position;
    const std::vector<Eigen::Vector3d> hull = robotHullWorld(robot, s);
    for (const auto& b : boxes)
      if (hullIntersectsBox(hull, b)) {
        if (a.box_collisions == 0) a.first_collision_t = t;
        ++a.box_collisions;
        break;
      }
  }
  const CoupledState s0 = traj.sample(robot, 0.0);
  const StartState& st = req.start;
  a.start_error = std::max({(s0.position - st.position).cwiseAbs().maxCoeff(), (s0.velocity - st.velocity).cwiseAbs().maxCoeff(),
                            (s0.acceleration - st.acceleration).cwiseAbs().maxCoeff(), std::abs(s0.yaw - st.yaw),
                            std::abs(s0.yaw_rate - st.yaw_rate), (s0.joints - st.joints).cwiseAbs().maxCoeff(),
                            (s0.joint_rates - st.joint_rates).cwiseAbs().maxCoeff()});
  // Rates at T from the last segment itself (evaluate() would return 0 past the end).
  double tau = 0.0;
  const int last = traj.position.locate(T, &tau);
  auto segRate = [&](const PiecewisePolynomial& p, int deriv) {
    const auto& c = p.segments()[last].coeffs;
    double m = 0.0;
    for (int d = 0; d < c.rows(); ++d) m = std::max(m, std::abs(evaluatePolynomial(c.row(d), tau, deriv)));
    return m;
  };
  a.end_rate = std::max({segRate(traj.position, 1), segRate(traj.position, 2), segRate(traj.yaw, 1), segRate(traj.joints, 1)});
  const CoupledState sT = traj.sample(robot, T);
  a.ee_position_error = (sT.ee_position - req.goal.position).norm();
  if (req.goal.mode == DirectionMode::kFixed) {
    const double c = std::clamp(sT.ee_direction.normalized().dot(req.goal.direction.normalized()), -1.0, 1.0);
    a.ee_direction_error_deg = std::acos(c) * 180.0 / M_PI;
  } else if (req.goal.mode == DirectionMode::kRange) {
    for (int c = 0; c < 3; ++c)
      a.ee_direction_range_excess = std::max({a.ee_direction_range_excess, sT.ee_direction(c) - req.goal.direction_max(c),
                                              req.goal.direction_min(c) - sT.ee_direction(c)});
  }
  return a;
}

}  // namespace am_planning
