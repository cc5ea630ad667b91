#include "am_planning/safety/trajectory_guard.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace am_planning {
namespace {

constexpr char kAxis[3] = {'x', 'y', 'z'};

GuardCheck fail(GuardFault fault, const std::string& reason) { return GuardCheck{fault, reason}; }

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

bool allFinite(const PiecewisePolynomial& p) {
  for (const auto& s : p.segments())
    if (!s.coeffs.allFinite()) return false;
  return true;
}

/// Largest coefficient count (degree + 1) over the segments.
int coeffCount(const PiecewisePolynomial& p) {
  int n = 0;
  for (const auto& s : p.segments()) n = std::max(n, static_cast<int>(s.coeffs.cols()));
  return n;
}

/// Largest jump of derivatives 0..max_derivative at the boundary between segments i and i+1.
double boundaryJump(const PiecewisePolynomial& p, int i, int max_derivative, int* worst_derivative) {
  const PolynomialSegment& a = p.segments()[i];
  const PolynomialSegment& b = p.segments()[i + 1];
  double worst = 0.0;
  for (int k = 0; k <= max_derivative; ++k)
    for (int d = 0; d < a.coeffs.rows(); ++d) {
      const double jump = std::abs(evaluatePolynomial(a.coeffs.row(d), a.duration, k) -
                                   evaluatePolynomial(b.coeffs.row(d), 0.0, k));
      if (!(jump <= worst)) {  // NaN counts as the worst
        worst = std::isfinite(jump) ? jump : std::numeric_limits<double>::infinity();
        *worst_derivative = k;
      }
    }
  return worst;
}

}  // namespace

const char* toString(GuardFault fault) {
  switch (fault) {
    case GuardFault::kNone: return "ok";
    case GuardFault::kMalformed: return "malformed";
    case GuardFault::kNonFinite: return "non-finite";
    case GuardFault::kGeofence: return "geofence";
    case GuardFault::kDynamicLimit: return "dynamic limit";
    case GuardFault::kJointLimit: return "joint limit";
    case GuardFault::kDiscontinuity: return "discontinuity";
    case GuardFault::kStartOffset: return "start offset";
    case GuardFault::kSetpointJump: return "setpoint jump";
  }
  return "unknown";
}

double angleDifference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

std::string TrajectoryGuardConfig::validate() const {
  std::ostringstream why;
  if (!geofence_min.allFinite() || !geofence_max.allFinite())
    why << "geofence_min and geofence_max must be set (3 finite numbers each, m); ";
  else if ((geofence_min.array() >= geofence_max.array()).any())
    why << "geofence_min " << geofence_min.transpose() << " must be < geofence_max " << geofence_max.transpose()
        << " per axis; ";
  auto positive = [&](const char* name, double v) {
    if (!(v > 0.0 && std::isfinite(v))) why << name << " must be > 0 (got " << v << "); ";
  };
  for (int i = 0; i < 3; ++i) {
    positive(("v_max[" + std::to_string(i) + "]").c_str(), v_max(i));
    positive(("a_max[" + std::to_string(i) + "]").c_str(), a_max(i));
  }
  positive("yaw_rate_max", yaw_rate_max);
  const int dof = robot.dof();
  if (joint_rate_max.size() != dof || joint_min.size() != dof || joint_max.size() != dof)
    why << "joint_rate_max, joint_min and joint_max need one entry per joint of the arm (" << dof << "; got "
        << joint_rate_max.size() << ", " << joint_min.size() << ", " << joint_max.size() << "); ";
  for (int j = 0; j < std::min<int>({dof, static_cast<int>(joint_rate_max.size()), static_cast<int>(joint_min.size()),
                                     static_cast<int>(joint_max.size())});
       ++j) {
    positive(("joint_rate_max[" + std::to_string(j) + "]").c_str(), joint_rate_max(j));
    if (!(joint_min(j) < joint_max(j)))
      why << "joint_min[" << j << "] must be < joint_max[" << j << "] (got " << joint_min(j) << ", " << joint_max(j)
          << "); ";
  }
  if (!(limit_tolerance >= 0.0 && limit_tolerance <= 0.5))
    why << "limit_tolerance must be in [0, 0.5] (got " << limit_tolerance << "); ";
  if (!(joint_limit_tolerance >= 0.0 && joint_limit_tolerance <= 0.1))
    why << "joint_limit_tolerance must be in [0, 0.1] rad (got " << joint_limit_tolerance << "); ";
  positive("max_start_offset_m", max_start_offset_m);
  positive("max_start_velocity_offset", max_start_velocity_offset);
  positive("max_start_yaw_offset", max_start_yaw_offset);
  positive("max_start_joint_offset", max_start_joint_offset);
  positive("max_boundary_jump", max_boundary_jump);
  if (!(check_dt > 0.0 && check_dt <= 0.05)) why << "check_dt must be in (0, 0.05] s (got " << check_dt << "); ";
  positive("max_duration_s", max_duration_s);
  if (max_segments < 1) why << "max_segments must be >= 1 (got " << max_segments << "); ";
  if (max_degree < 1 || max_degree > 255) why << "max_degree must be in [1, 255] (got " << max_degree << "); ";
  const std::string robot_why = robot.validate();
  if (!robot_why.empty()) why << "robot: " << robot_why;
  return why.str();
}

TrajectoryGuard::TrajectoryGuard(TrajectoryGuardConfig config) : config_(std::move(config)) {
  const std::string why = config_.validate();
  if (!why.empty()) throw std::invalid_argument("TrajectoryGuardConfig: " + why);
}

GuardCheck TrajectoryGuard::checkStructure(const CoupledTrajectory& t) const {
  const int n = t.position.numSegments();
  if (n == 0) return fail(GuardFault::kMalformed, "trajectory has no segments");
  if (n > config_.max_segments)
    return fail(GuardFault::kMalformed, fmt("trajectory has %d segments (at most %d)", n, config_.max_segments));
  const int dof = config_.robot.dof();
  if (t.position.dimension() != 3 || t.yaw.dimension() != 1 || t.joints.dimension() != dof)
    return fail(GuardFault::kMalformed, fmt("signal dimensions are %d/%d/%d, expected position 3, yaw 1, joints %d",
                                            t.position.dimension(), t.yaw.dimension(), t.joints.dimension(), dof));
  if (t.yaw.numSegments() != n || t.joints.numSegments() != n)
    return fail(GuardFault::kMalformed, fmt("position, yaw and joints have %d/%d/%d segments", n,
                                            t.yaw.numSegments(), t.joints.numSegments()));
  for (int i = 0; i < n; ++i) {
    const double d = t.position.segments()[i].duration;
    if (!(std::isfinite(d) && d > 0.0))
      return fail(GuardFault::kMalformed, fmt("segment %d has duration %g s (must be finite and > 0)", i, d));
    if (std::abs(t.yaw.segments()[i].duration - d) > 1e-9 || std::abs(t.joints.segments()[i].duration - d) > 1e-9)
      return fail(GuardFault::kMalformed, fmt("segment %d has different durations in position, yaw and joints", i));
  }
  if (!(t.duration() <= config_.max_duration_s))
    return fail(GuardFault::kMalformed,
                fmt("trajectory lasts %g s (at most max_duration_s %g s)", t.duration(), config_.max_duration_s));
  const int np = coeffCount(t.position), ny = coeffCount(t.yaw), nj = coeffCount(t.joints);
  if (np < 2)
    return fail(GuardFault::kMalformed, "position polynomials have degree 0 (a constant position carries no motion)");
  if (ny < 1 || nj < 1 || std::max({np, ny, nj}) - 1 > config_.max_degree)
    return fail(GuardFault::kMalformed, fmt("polynomial degrees %d/%d/%d outside [0, %d]", np - 1, ny - 1, nj - 1,
                                            config_.max_degree));
  if (!allFinite(t.position) || !allFinite(t.yaw) || !allFinite(t.joints))
    return fail(GuardFault::kNonFinite, "a polynomial coefficient is not finite");
  return {};
}

GuardCheck TrajectoryGuard::checkBoundaries(const CoupledTrajectory& t) const {
  double start = 0.0;
  for (int i = 0; i + 1 < t.position.numSegments(); ++i) {
    start += t.position.segments()[i].duration;
    struct {
      const PiecewisePolynomial* p;
      int derivatives;
      const char* name;
    } signals[3] = {{&t.position, 2, "position"}, {&t.yaw, 1, "yaw"}, {&t.joints, 1, "joints"}};
    for (const auto& s : signals) {
      int k = 0;
      const double jump = boundaryJump(*s.p, i, s.derivatives, &k);
      if (!(jump <= config_.max_boundary_jump))
        return fail(GuardFault::kDiscontinuity,
                    fmt("%s derivative %d jumps by %g at t = %.3f s (segment %d to %d; tolerance %g)", s.name, k, jump,
                        start, i, i + 1, config_.max_boundary_jump));
    }
  }
  return {};
}

GuardCheck TrajectoryGuard::checkSample(const CoupledState& s) const {
  const TrajectoryGuardConfig& c = config_;
  const double f = 1.0 + c.limit_tolerance;
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.acceleration.allFinite() || !std::isfinite(s.yaw) ||
      !std::isfinite(s.yaw_rate) || !s.joints.allFinite() || !s.joint_rates.allFinite() || !s.ee_position.allFinite())
    return fail(GuardFault::kNonFinite, fmt("the state at t = %.3f s is not finite", s.t));
  const Eigen::Vector3d* points[2] = {&s.position, &s.ee_position};
  const char* names[2] = {"multirotor", "end-effector"};
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) {
      const double v = (*points[k])(i);
      if (v < c.geofence_min(i) || v > c.geofence_max(i))
        return fail(GuardFault::kGeofence,
                    fmt("%s leaves the geofence at t = %.3f s: %c = %.3f m outside [%.3f, %.3f]", names[k], s.t,
                        kAxis[i], v, c.geofence_min(i), c.geofence_max(i)));
    }
  for (int i = 0; i < 3; ++i) {
    if (std::abs(s.velocity(i)) > c.v_max(i) * f)
      return fail(GuardFault::kDynamicLimit, fmt("velocity %c = %.3f m/s at t = %.3f s exceeds %.3f m/s (+%.0f %%)",
                                                 kAxis[i], s.velocity(i), s.t, c.v_max(i), 100 * c.limit_tolerance));
    if (std::abs(s.acceleration(i)) > c.a_max(i) * f)
      return fail(GuardFault::kDynamicLimit,
                  fmt("acceleration %c = %.3f m/s^2 at t = %.3f s exceeds %.3f m/s^2 (+%.0f %%)", kAxis[i],
                      s.acceleration(i), s.t, c.a_max(i), 100 * c.limit_tolerance));
  }
  if (std::abs(s.yaw_rate) > c.yaw_rate_max * f)
    return fail(GuardFault::kDynamicLimit, fmt("yaw rate %.3f rad/s at t = %.3f s exceeds %.3f rad/s (+%.0f %%)",
                                               s.yaw_rate, s.t, c.yaw_rate_max, 100 * c.limit_tolerance));
  for (int j = 0; j < c.joint_rate_max.size(); ++j) {
    if (std::abs(s.joint_rates(j)) > c.joint_rate_max(j) * f)
      return fail(GuardFault::kDynamicLimit,
                  fmt("joint %d rate %.3f rad/s at t = %.3f s exceeds %.3f rad/s (+%.0f %%)", j + 1, s.joint_rates(j),
                      s.t, c.joint_rate_max(j), 100 * c.limit_tolerance));
    if (s.joints(j) < c.joint_min(j) - c.joint_limit_tolerance || s.joints(j) > c.joint_max(j) + c.joint_limit_tolerance)
      return fail(GuardFault::kJointLimit, fmt("joint %d = %.3f rad at t = %.3f s leaves its limits [%.3f, %.3f]",
                                               j + 1, s.joints(j), s.t, c.joint_min(j), c.joint_max(j)));
  }
  return {};
}

GuardCheck TrajectoryGuard::checkTrajectory(const CoupledTrajectory& t) const {
  GuardCheck r = checkStructure(t);
  if (!r.ok()) return r;
  r = checkBoundaries(t);
  if (!r.ok()) return r;
  const double T = t.duration();
  const long n = static_cast<long>(std::floor(T / config_.check_dt));
  for (long k = 0; k <= n + 1; ++k) {
    const double tk = k <= n ? k * config_.check_dt : T;  // every check_dt, then the end itself
    r = checkSample(t.sample(config_.robot, std::min(tk, T)));
    if (!r.ok()) return r;
  }
  return {};
}

GuardCheck TrajectoryGuard::checkStart(const CoupledState& start, const CoupledState& reference) const {
  const TrajectoryGuardConfig& c = config_;
  const double dp = (start.position - reference.position).norm();
  if (!(dp <= c.max_start_offset_m))
    return fail(GuardFault::kStartOffset, fmt("trajectory starts %.3f m from the commanded position (tolerance %.3f m)",
                                              dp, c.max_start_offset_m));
  const double dv = (start.velocity - reference.velocity).norm();
  if (!(dv <= c.max_start_velocity_offset))
    return fail(GuardFault::kStartOffset,
                fmt("trajectory starts %.3f m/s from the commanded velocity (tolerance %.3f m/s)", dv,
                    c.max_start_velocity_offset));
  const double dyaw = std::abs(angleDifference(start.yaw, reference.yaw));
  if (!(dyaw <= c.max_start_yaw_offset))
    return fail(GuardFault::kStartOffset, fmt("trajectory starts %.3f rad from the commanded yaw (tolerance %.3f rad)",
                                              dyaw, c.max_start_yaw_offset));
  const double dq = (start.joints - reference.joints).cwiseAbs().maxCoeff();
  if (!(dq <= c.max_start_joint_offset))
    return fail(GuardFault::kStartOffset,
                fmt("trajectory starts %.3f rad from the commanded joints (tolerance %.3f rad)", dq,
                    c.max_start_joint_offset));
  return {};
}

GuardCheck TrajectoryGuard::checkStep(const CoupledState& prev, const CoupledState& next, double dt, bool takeover,
                                      bool check_velocity) const {
  const TrajectoryGuardConfig& c = config_;
  const double f = (1.0 + c.limit_tolerance) * std::max(dt, 0.0);
  constexpr double kSlack = 1e-6;  // rounding
  const double dp_extra = takeover ? c.max_start_offset_m : 0.0;
  for (int i = 0; i < 3; ++i) {
    const double step = std::abs(next.position(i) - prev.position(i));
    const double allowed = c.v_max(i) * f + dp_extra + kSlack;
    if (!(step <= allowed))
      return fail(GuardFault::kSetpointJump, fmt("setpoint %c jumps %.3f m in %.3f s (at most %.3f m)", kAxis[i], step,
                                                 dt, allowed));
    if (check_velocity) {
      const double dv = std::abs(next.velocity(i) - prev.velocity(i));
      const double allowed_v = c.a_max(i) * f + (takeover ? c.max_start_velocity_offset : 0.0) + kSlack;
      if (!(dv <= allowed_v))
        return fail(GuardFault::kSetpointJump, fmt("setpoint velocity %c jumps %.3f m/s in %.3f s (at most %.3f m/s)",
                                                   kAxis[i], dv, dt, allowed_v));
    }
  }
  const double dyaw = std::abs(angleDifference(next.yaw, prev.yaw));
  const double allowed_yaw = c.yaw_rate_max * f + (takeover ? c.max_start_yaw_offset : 0.0) + kSlack;
  if (!(dyaw <= allowed_yaw))
    return fail(GuardFault::kSetpointJump,
                fmt("setpoint yaw jumps %.3f rad in %.3f s (at most %.3f rad)", dyaw, dt, allowed_yaw));
  for (int j = 0; j < c.joint_rate_max.size(); ++j) {
    const double dq = std::abs(next.joints(j) - prev.joints(j));
    const double allowed_q = c.joint_rate_max(j) * f + (takeover ? c.max_start_joint_offset : 0.0) + kSlack;
    if (!(dq <= allowed_q))
      return fail(GuardFault::kSetpointJump,
                  fmt("setpoint joint %d jumps %.3f rad in %.3f s (at most %.3f rad)", j + 1, dq, dt, allowed_q));
  }
  return {};
}

}  // namespace am_planning
