// The coupled planner: request checks -> end configuration (closed-form arm IK + map check)
// -> corridor -> reduced NLP (CoupledNlp) solved by NLopt SLSQP over screened, re-chosen
// sampled rows -> dense check and refinement -> final verification.
#include "am_planning/planner.h"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "am_planning/coupled_nlp.h"
#include "am_planning/trajectory_audit.h"
#include "planner_time_allocation.h"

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
  for (int d = 0; d < 2; ++d)
    if (!(limits.joint_rate_max(d) > 0.0))
      why << "limits.joint_rate_max[" << d << "] must be > 0 (got " << limits.joint_rate_max(d) << "); ";
  const double w[4] = {weights.jerk, weights.yaw_rate, weights.joint_rate, weights.time};
  for (int k = 0; k < 4; ++k)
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
  return why.str();
}

CoupledPlanner::CoupledPlanner(const RobotConfig& robot, const PlannerConfig& config)
    : robot_(robot), config_(config), corridor_builders_(std::make_shared<const CorridorBuilderSet>(config.corridor)) {}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double wrapToPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

/// Text of an NLopt result code. Our own: nlopt_result_to_string() only exists from NLopt
/// 2.6.2 on, and nlopt.h has no version macro to test for it (Noetic ships 2.6.1).
const char* nloptResultText(nlopt_result code) {
  switch (code) {
    case NLOPT_FAILURE: return "generic failure";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
    case NLOPT_FORCED_STOP: return "forced stop";
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval reached";
    case NLOPT_FTOL_REACHED: return "ftol reached";
    case NLOPT_XTOL_REACHED: return "xtol reached";
    case NLOPT_MAXEVAL_REACHED: return "maxeval reached";
    case NLOPT_MAXTIME_REACHED: return "maxtime reached";
    default: return "unknown result";
  }
}

/// World hull points at one state: vertices, plus points along every vertex pair (a web that
/// covers edges and diagonals of the hull), spaced at most `spacing`.
std::vector<Eigen::Vector3d> hullProbePoints(const RobotConfig& robot, const Eigen::Vector3d& x, const Eigen::Matrix3d& R,
                                             const Eigen::Vector2d& theta, double spacing) {
  const std::vector<Eigen::Vector3d> vb = robotHullVerticesBody(robot, theta);
  std::vector<Eigen::Vector3d> w;
  for (const auto& v : vb) w.push_back(x + R * v);
  const size_t nv = w.size();
  for (size_t i = 0; i < nv; ++i)
    for (size_t j = i + 1; j < nv; ++j) {
      const int k = static_cast<int>(std::ceil((w[i] - w[j]).norm() / spacing));
      for (int m = 1; m < k; ++m) w.push_back(w[i] + (w[j] - w[i]) * (static_cast<double>(m) / k));
    }
  return w;
}

std::string vecStr(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

/// A candidate end configuration (hover at the goal).
struct EndCandidate {
  double yaw, theta1, theta2;
  double score;  ///< s, time the slowest of the yaw/joint moves needs at its rate limit
  double tie;    ///< s, sum of those times: among equal scores, the smaller total move
};

struct EndChoice {
  PlanStatus status{PlanStatus::kSuccess};
  std::string reason;
  FinalConfigMap map;
  Eigen::VectorXd p0;  ///< initial parameters
  Eigen::Vector3d body_goal;
  double yaw{0.0};
  Eigen::Vector2d theta{Eigen::Vector2d::Zero()};
};

// ---------------------------------------------------------------- NLopt plumbing
struct ActiveRow {
  int sample;
  int row;
};

struct SolveContext {
  CoupledNlp* nlp{nullptr};
  Eigen::VectorXd scale;  // z = scale .* u: the solver sees u, of order one in every entry
  const std::vector<SamplePoint>* samples{nullptr};
  std::vector<std::pair<int, std::vector<int>>> groups;  // sample -> its active local rows
  int num_rows{0};
  nlopt_opt opt{nullptr};
  std::string error;
  Eigen::VectorXd vals;  // constraint callback buffers
  Eigen::MatrixXd jac;
};

double objectiveCb(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<SolveContext*>(data);
  try {
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x, n).cwiseProduct(ctx->scale);
    Eigen::VectorXd g;
    const double f = ctx->nlp->cost(z, grad ? &g : nullptr);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = g.cwiseProduct(ctx->scale);
    return f;
  } catch (const std::exception& e) {
    // Never let an exception cross NLopt's C frames: stop the solver and report it.
    ctx->error = e.what();
    nlopt_force_stop(ctx->opt);
    return std::numeric_limits<double>::max();
  }
}

void constraintCb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<SolveContext*>(data);
  try {
    const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x, n).cwiseProduct(ctx->scale);
    Eigen::VectorXd& vals = ctx->vals;  // persistent: no allocation per sample group
    Eigen::MatrixXd& jac = ctx->jac;
    unsigned r = 0;
    for (const auto& [s, rows] : ctx->groups) {
      ctx->nlp->sampleRows(z, (*ctx->samples)[s], &vals, grad ? &jac : nullptr, &rows);
      for (size_t i = 0; i < rows.size(); ++i) {
        result[r] = vals(rows[i]);
        if (grad)
          Eigen::Map<Eigen::RowVectorXd>(grad + static_cast<size_t>(r) * n, n) =
              jac.row(static_cast<int>(i)).cwiseProduct(ctx->scale.transpose());
        ++r;
      }
    }
    const int mt = ctx->nlp->numTerminalRows();
    if (mt > 0) {
      ctx->nlp->terminalRows(z, &vals, grad ? &jac : nullptr);
      for (int k = 0; k < mt; ++k, ++r) {
        result[r] = vals(k);
        if (grad)
          Eigen::Map<Eigen::RowVectorXd>(grad + static_cast<size_t>(r) * n, n) = jac.row(k).cwiseProduct(ctx->scale.transpose());
      }
    }
    (void)m;
  } catch (const std::exception& e) {
    ctx->error = e.what();
    nlopt_force_stop(ctx->opt);
    for (unsigned r = 0; r < m; ++r) result[r] = 1e6;
  }
}

struct SolveOutcome {
  nlopt_result code{NLOPT_FAILURE};
  int evals{0};
  std::string error;
};

SolveOutcome runSlsqp(CoupledNlp& nlp, const std::vector<SamplePoint>& samples, const std::set<std::pair<int, int>>& active,
                      const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, const Eigen::VectorXd& scale,
                      Eigen::VectorXd* z, int max_evals, double max_time_s) {
  SolveOutcome out;
  SolveContext ctx;
  ctx.nlp = &nlp;
  ctx.samples = &samples;
  std::map<int, std::vector<int>> grouped;
  for (const auto& [s, r] : active) grouped[s].push_back(r);
  for (auto& [s, rows] : grouped) {
    ctx.groups.emplace_back(s, rows);
    ctx.num_rows += static_cast<int>(rows.size());
  }
  const int m = ctx.num_rows + nlp.numTerminalRows();
  const unsigned n = static_cast<unsigned>(z->size());
  ctx.scale = scale;
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  ctx.opt = opt;
  const Eigen::VectorXd lbu = lb.cwiseQuotient(scale), ubu = ub.cwiseQuotient(scale);
  nlopt_set_lower_bounds(opt, lbu.data());
  nlopt_set_upper_bounds(opt, ubu.data());
  nlopt_set_min_objective(opt, objectiveCb, &ctx);
  if (m > 0) {
    std::vector<double> tol(m, 1e-7);
    nlopt_add_inequality_mconstraint(opt, m, constraintCb, &ctx, tol.data());
  }
  nlopt_set_ftol_rel(opt, 1e-5);
  nlopt_set_xtol_rel(opt, 1e-6);
  nlopt_set_maxeval(opt, std::max(1, max_evals));
  nlopt_set_maxtime(opt, std::max(1e-3, max_time_s));
  for (int i = 0; i < z->size(); ++i) (*z)(i) = std::clamp((*z)(i), lb(i), ub(i));
  Eigen::VectorXd u = z->cwiseQuotient(scale);
  double f = 0.0;
  out.code = nlopt_optimize(opt, u.data(), &f);
  *z = u.cwiseProduct(scale);
  out.evals = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  out.error = ctx.error;
  return out;
}

/// Chebyshev-like centre of the overlap of two polyhedra, pulled towards p_ref: maximise the
/// inscribed radius t (capped, so that big overlaps do not drag the point far off the path).
Eigen::Vector3d overlapPoint(const am_mapping::Polyhedron& a, const am_mapping::Polyhedron& b, const Eigen::Vector3d& p_ref,
                             double t_cap) {
  struct Data {
    Eigen::Matrix<double, Eigen::Dynamic, 3> A;
    Eigen::VectorXd b;
    Eigen::Vector3d ref;
  } d;
  d.A.resize(a.numFaces() + b.numFaces(), 3);
  d.A << a.A, b.A;
  d.b.resize(d.A.rows());
  d.b << a.b, b.b;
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
  const Eigen::Vector3d p(x[0], x[1], x[2]);
  if (!p.allFinite()) return p_ref;
  return p;
}

/// Rest-to-rest time of a trapezoidal (bang-coast-bang) profile over distance d.
double trapezoidTime(double d, double v, double a) {
  d = std::abs(d);
  if (d <= v * v / a) return 2.0 * std::sqrt(d / a);
  return d / v + v / a;
}

}  // namespace

// ------------------------------------------------------------------------------------------
namespace {

class PlanRun {
 public:
  PlanRun(const RobotConfig& robot, const PlannerConfig& cfg, const PlanRequest& req, const am_mapping::OccupancyMap& map,
          const CorridorBuilderSet* builders)
      : robot_(robot), cfg_(cfg), req_(req), map_(map), builders_(builders), t0_(Clock::now()) {}

  PlanResult run();

 private:
  PlanResult fail(PlanStatus s, const std::string& why) {
    result_.status = s;
    result_.reason = why;
    result_.trajectory = CoupledTrajectory();
    result_.stats.total_time_ms = msSince(t0_);
    return result_;
  }
  double remaining() const { return cfg_.max_solve_time_s - msSince(t0_) / 1000.0; }
  std::string checkRequest() const;
  EndChoice chooseEnd() const;
  /// `why` (optional) gets the reason when the pose is not free.
  bool endPoseFree(double yaw, const Eigen::Vector2d& th, double clearance, Eigen::Vector3d* body,
                   std::string* why = nullptr) const;
  bool solveOnCorridor(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                       const EndChoice& end, bool restart, PlanStatus* fail_status, std::string* fail_reason);
  std::string verify(CoupledNlp& nlp, const Eigen::VectorXd& z, DenseCheck* dc) const;

  /// The exact audit of a solved trajectory (see trajectory_audit.h); empty when it passes.
  std::string auditResult(const CoupledTrajectory& traj, TrajectoryAudit* audit) const;

  const RobotConfig& robot_;
  PlannerConfig cfg_;  ///< a copy: an audit repair raises its safety margin for a re-solve
  const PlanRequest& req_;
  const am_mapping::OccupancyMap& map_;
  const CorridorBuilderSet* builders_;  ///< one per search clearance, shared across calls
  Clock::time_point t0_;
  PlanResult result_;
};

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
  for (int d = 0; d < 2; ++d)
    if (s.joints(d) < robot_.joint_min(d) - 1e-9 || s.joints(d) > robot_.joint_max(d) + 1e-9)
      return "start joint " + std::to_string(d + 1) + " = " + std::to_string(s.joints(d)) + " rad is outside its limits";
  for (int d = 0; d < 3; ++d)
    if (std::abs(s.velocity(d)) > cfg_.limits.v_max(d) * 1.001 || std::abs(s.acceleration(d)) > cfg_.limits.a_max(d) * 1.001)
      return "start velocity/acceleration exceeds the limits";
  return "";
}

bool PlanRun::endPoseFree(double yaw, const Eigen::Vector2d& th, double clearance, Eigen::Vector3d* body,
                          std::string* why) const {
  const Eigen::Matrix3d R = rotZ(yaw);
  const Eigen::Vector3d pee = armForwardKinematics(robot_, th).end_effector;
  const Eigen::Vector3d x = req_.goal.position - R * pee;
  *body = x;
  const double reach = cfg_.envelope == Envelope::kSphere ? cfg_.sphere_radius : 0.35;
  for (int d = 0; d < 3; ++d)
    if (x(d) - reach < map_.boundsMin()(d) || x(d) + reach > map_.boundsMax()(d)) {
      if (why) *why = "the robot at " + vecStr(x) + " would leave the map bounds";
      return false;
    }
  const double res = map_.resolution();
  if (cfg_.envelope == Envelope::kSphere) {
    const double dist = map_.distanceToObstacle(x, cfg_.sphere_radius + 1.0);
    if (dist >= cfg_.sphere_radius + cfg_.safety_margin + res) return true;
    if (why) {
      std::ostringstream w;
      w.precision(3);
      w << "the sphere envelope at " << vecStr(x) << " has " << dist << " m to the nearest obstacle, it needs "
        << cfg_.sphere_radius + cfg_.safety_margin + res << " m";
      *why = w.str();
    }
    return false;
  }
  // The hull must be free with room to spare: the last corridor polyhedron must hold it.
  for (const auto& p : hullProbePoints(robot_, x, R, th, 0.5 * res))
    if (map_.isOccupied(p)) {
      if (why) *why = "the robot hull at " + vecStr(x) + " meets an occupied voxel near " + vecStr(p);
      return false;
    }
  // Clearance for the corridor decomposition around the goal; the end effector itself sits
  // on the goal point (already checked free), which may be right at an obstacle surface.
  const std::vector<Eigen::Vector3d> vb = robotHullVerticesBody(robot_, th);
  for (size_t k = 0; k + 1 < vb.size(); ++k) {
    const double dist = map_.distanceToObstacle(x + R * vb[k], 1.0);
    if (dist < cfg_.safety_margin + clearance) {
      if (why) {
        std::ostringstream w;
        w.precision(3);
        w << "the robot hull at " << vecStr(x) << " has a vertex " << dist << " m from an obstacle (needs "
          << cfg_.safety_margin + clearance << " m)";
        *why = w.str();
      }
      return false;
    }
  }
  return true;
}

EndChoice PlanRun::chooseEnd() const {
  EndChoice out;
  const EeGoal& g = req_.goal;
  const StartState& s = req_.start;
  const Eigen::Vector2d jmin = robot_.joint_min, jmax = robot_.joint_max;
  const double t12_min = jmin.sum(), t12_max = jmax.sum();
  // Candidate (yaw, theta12) pairs that meet the direction goal; theta1 is gridded below.
  struct Dir {
    double yaw;
    double t12;
    bool yaw_free, t12_free;
  };
  std::vector<Dir> dirs;
  auto nearYaw = [&](double yaw) { return s.yaw + wrapToPi(yaw - s.yaw); };
  if (g.mode == DirectionMode::kNone) {
    for (int k = -12; k <= 12; ++k) dirs.push_back({s.yaw + 0.25 * k, 0.0, true, true});
  } else if (g.mode == DirectionMode::kFixed) {
    const Eigen::Vector3d a = g.direction.normalized();
    const double h = std::hypot(a.x(), a.y());
    const double t12a = std::atan2(-a.z(), h);  // branch cos(t12) >= 0
    const double t12b = M_PI - t12a;            // branch cos(t12) <= 0, heading flipped
    for (int br = 0; br < 2; ++br) {
      double t12 = br == 0 ? t12a : t12b;
      // Bring t12 into the reachable interval if a 2 pi shift does it.
      for (double sh : {0.0, 2 * M_PI, -2 * M_PI})
        if (t12 + sh >= t12_min && t12 + sh <= t12_max) {
          t12 += sh;
          break;
        }
      if (t12 < t12_min || t12 > t12_max) continue;
      if (h < 1e-6) {
        for (int k = -12; k <= 12; ++k) dirs.push_back({s.yaw + 0.25 * k, t12, true, false});
      } else {
        const double yaw = br == 0 ? std::atan2(a.y(), a.x()) : std::atan2(-a.y(), -a.x());
        dirs.push_back({nearYaw(yaw), t12, false, false});
      }
    }
    if (dirs.empty()) {
      out.status = PlanStatus::kGoalOutOfWorkspace;
      out.reason = "goal direction " + vecStr(a) + " needs theta1+theta2 outside the joint limits [" +
                   std::to_string(t12_min) + ", " + std::to_string(t12_max) + "] rad";
      return out;
    }
  } else {
    const bool t12_fixed = g.direction_max.z() - g.direction_min.z() < 1e-6;
    std::vector<double> t12s;
    if (t12_fixed) {
      const double az = std::clamp(0.5 * (g.direction_min.z() + g.direction_max.z()), -1.0, 1.0);
      for (double t : {std::asin(-az), M_PI - std::asin(-az)})
        if (t >= t12_min && t <= t12_max) t12s.push_back(t);
    } else {
      for (double t = t12_min; t <= t12_max; t += 0.02) t12s.push_back(t);
    }
    // Keep directions inside the range with a margin of a fifth of each width.
    for (double t12 : t12s)
      for (double dy = -M_PI; dy < M_PI; dy += 0.01) {
        const double yaw = s.yaw + dy;
        const Eigen::Vector3d a(std::cos(yaw) * std::cos(t12), std::sin(yaw) * std::cos(t12), -std::sin(t12));
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
          const double m = 0.2 * (g.direction_max(c) - g.direction_min(c));
          if (a(c) < g.direction_min(c) + m - 1e-9 || a(c) > g.direction_max(c) - m + 1e-9) ok = false;
        }
        if (ok) dirs.push_back({yaw, t12, true, !t12_fixed});
      }
    if (dirs.empty()) {
      out.status = PlanStatus::kGoalOutOfWorkspace;
      out.reason = "no reachable approach direction lies inside the goal direction range";
      return out;
    }
  }
  // Score by the time the yaw and joint moves need at their rate limits (the scarce resource).
  std::vector<EndCandidate> cands;
  const double step = 0.1;
  // Without a direction goal the zero-move candidate (start yaw and joints, score 0) is the
  // one tried first; when it is in the map and free at the first pass's clearance it is the
  // choice, so the ~20k others need not be generated (about a millisecond).
  bool zero_move_free = false;
  if (g.mode == DirectionMode::kNone) {
    const Eigen::Vector3d x = g.position - rotZ(s.yaw) * armForwardKinematics(robot_, s.joints).end_effector;
    bool inb = true;
    for (int d = 0; d < 3; ++d) inb = inb && x(d) > map_.boundsMin()(d) && x(d) < map_.boundsMax()(d);
    Eigen::Vector3d body0;
    if (inb && endPoseFree(s.yaw, s.joints, 0.1, &body0)) {
      zero_move_free = true;
      cands.push_back({s.yaw, s.joints(0), s.joints(1), 0.0, 0.0});
    }
  }
  for (const Dir& d : zero_move_free ? std::vector<Dir>() : dirs) {
    std::vector<double> t1s = {s.joints(0)};
    for (double t1 = jmin(0); t1 <= jmax(0) + 1e-9; t1 += step) t1s.push_back(t1);
    for (double t1 : t1s) {
      std::vector<double> t2s;
      if (g.mode == DirectionMode::kNone) {
        t2s.push_back(s.joints(1));
        for (double t2 = jmin(1); t2 <= jmax(1) + 1e-9; t2 += step) t2s.push_back(t2);
      } else {
        t2s.push_back(d.t12 - t1);
      }
      for (double t2 : t2s) {
        if (t1 < jmin(0) || t1 > jmax(0) || t2 < jmin(1) || t2 > jmax(1)) continue;
        const double my = std::abs(d.yaw - s.yaw) / cfg_.limits.yaw_rate_max;
        const double m1 = std::abs(t1 - s.joints(0)) / cfg_.limits.joint_rate_max(0);
        const double m2 = std::abs(t2 - s.joints(1)) / cfg_.limits.joint_rate_max(1);
        cands.push_back({d.yaw, t1, t2, std::max({my, m1, m2}), my + m1 + m2});
      }
    }
  }
  // Usually the cheapest candidate is free: put it first in O(n) and sort the rest only if
  // it is not (sorting ~20k candidates costs about a millisecond).
  const auto by_score = [](const EndCandidate& a, const EndCandidate& b) {
    return a.score < b.score || (a.score == b.score && a.tie < b.tie);
  };
  if (!cands.empty()) std::iter_swap(cands.begin(), std::min_element(cands.begin(), cands.end(), by_score));
  bool sorted = false;
  bool any_in_bounds = false;
  const EndCandidate* best = nullptr;
  Eigen::Vector3d body;
  std::string first_why;  // why the cheapest in-map candidate is not free (for the reason)
  int tested_total = 0;
  // First pass wants 0.1 m around the hull (room for the goal polyhedron); the second accepts
  // 0.02 m. Bounded work: the ordering puts the cheap moves first.
  for (double clearance : {0.1, 0.02}) {
    int tested = 0;
    for (size_t ci = 0; ci < cands.size(); ++ci) {
      if (ci == 1 && !sorted) {
        std::sort(cands.begin() + 1, cands.end(), by_score);
        sorted = true;
      }
      const EndCandidate& c = cands[ci];
      if (remaining() <= 0.0) {
        out.status = PlanStatus::kTimeLimit;
        out.reason = "time limit of " + std::to_string(cfg_.max_solve_time_s) + " s reached choosing the end pose";
        return out;
      }
      if (++tested > 20000) break;
      Eigen::Vector3d x = req_.goal.position - rotZ(c.yaw) * armForwardKinematics(robot_, {c.theta1, c.theta2}).end_effector;
      bool inb = true;
      for (int d = 0; d < 3; ++d) inb = inb && x(d) > map_.boundsMin()(d) && x(d) < map_.boundsMax()(d);
      any_in_bounds = any_in_bounds || inb;
      if (!inb) continue;
      ++tested_total;
      if (endPoseFree(c.yaw, {c.theta1, c.theta2}, clearance, &body, first_why.empty() ? &first_why : nullptr)) {
        best = &c;
        break;
      }
    }
    if (best) break;
  }
  if (!best) {
    out.status = any_in_bounds ? PlanStatus::kGoalInCollision : PlanStatus::kGoalOutOfWorkspace;
    out.reason = any_in_bounds ? "no collision-free robot pose reaches the end-effector goal " + vecStr(g.position) +
                                     (g.mode == DirectionMode::kNone ? "" : " with the requested direction") + " (" +
                                     std::to_string(tested_total) + " end poses tried; the cheapest: " + first_why + ")"
                               : "the end-effector goal " + vecStr(g.position) + " needs the multirotor outside the map";
    return out;
  }
  out.body_goal = body;
  out.yaw = best->yaw;
  out.theta = {best->theta1, best->theta2};
  // Affine parametrisation of [yaw, theta1, theta2] by the free parameters p.
  FinalConfigMap& fm = out.map;
  std::vector<Eigen::Vector3d> cols;
  std::vector<double> lo, hi, p0;
  const double inf = HUGE_VAL;
  const Dir* dsel = nullptr;
  for (const Dir& d : dirs)
    if (std::abs(d.yaw - best->yaw) < 1e-12 && (g.mode == DirectionMode::kNone || std::abs(d.t12 - best->theta1 - best->theta2) < 1e-9)) {
      dsel = &d;
      break;
    }
  const bool yaw_free = g.mode == DirectionMode::kNone || (dsel && dsel->yaw_free);
  fm.offset.setZero();
  if (yaw_free) {
    cols.push_back(Eigen::Vector3d::UnitX());
    lo.push_back(-inf);
    hi.push_back(inf);
    p0.push_back(best->yaw);
  } else {
    fm.offset(0) = best->yaw;
  }
  if (g.mode == DirectionMode::kNone) {
    cols.push_back(Eigen::Vector3d::UnitY());
    cols.push_back(Eigen::Vector3d::UnitZ());
    lo.insert(lo.end(), {jmin(0), jmin(1)});
    hi.insert(hi.end(), {jmax(0), jmax(1)});
    p0.insert(p0.end(), {best->theta1, best->theta2});
  } else {
    const double t12 = best->theta1 + best->theta2;
    const bool t12_free = dsel && dsel->t12_free;
    // theta1 free, theta2 = t12 - theta1.
    cols.push_back(Eigen::Vector3d(0, 1, -1));
    if (t12_free) {
      cols.push_back(Eigen::Vector3d(0, 0, 1));
      lo.push_back(jmin(0));
      hi.push_back(jmax(0));
      lo.push_back(t12_min);
      hi.push_back(t12_max);
      p0.push_back(best->theta1);
      p0.push_back(t12);
    } else {
      fm.offset(2) = t12;
      lo.push_back(std::max(jmin(0), t12 - jmax(1)));
      hi.push_back(std::min(jmax(0), t12 - jmin(1)));
      p0.push_back(best->theta1);
    }
  }
  fm.J.resize(3, static_cast<int>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) fm.J.col(static_cast<int>(k)) = cols[k];
  fm.p_lower = Eigen::Map<Eigen::VectorXd>(lo.data(), static_cast<int>(lo.size()));
  fm.p_upper = Eigen::Map<Eigen::VectorXd>(hi.data(), static_cast<int>(hi.size()));
  out.p0 = Eigen::Map<Eigen::VectorXd>(p0.data(), static_cast<int>(p0.size()));
  return out;
}

std::string PlanRun::verify(CoupledNlp& nlp, const Eigen::VectorXd& z, DenseCheck* dc) const {
  // Limits within 0.5 % (the requirement is 1 %), clearance >= safety margin (- 0.1 mm), at 1 ms.
  *dc = nlp.denseCheck(z, 1e-3);
  std::ostringstream why;
  if (dc->max_violation > 5e-3 || dc->min_clearance < cfg_.safety_margin - 1e-4) {
    why << "dense check: max normalised violation " << dc->max_violation << ", min clearance " << dc->min_clearance;
    return why.str();
  }
  double vt = 0.0;
  Eigen::VectorXd vals;
  nlp.terminalRows(z, &vals, nullptr);
  if (vals.size() > 0) vt = vals.maxCoeff();
  if (vt > 1e-6) {
    why << "end-effector direction outside the range by " << vt;
    return why.str();
  }
  CoupledNlp& n = nlp;
  const CoupledTrajectory traj = n.trajectory(z);
  const CoupledState end = traj.sample(robot_, traj.duration());
  if ((end.ee_position - req_.goal.position).norm() > 1e-6) return "end-effector position misses the goal";
  if (req_.goal.mode == DirectionMode::kFixed && (end.ee_direction - req_.goal.direction.normalized()).norm() > 1e-6)
    return "end-effector direction misses the goal";
  // The check against the true geometry (boxes, occupied voxels) is the exact audit that
  // gates the success in run().
  return "";
}

bool PlanRun::solveOnCorridor(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                              const EndChoice& end_in, bool restart, PlanStatus* fail_status, std::string* fail_reason) {
  const int n = static_cast<int>(polys.size());
  // A restart after SLSQP ended infeasible (typically: it traded arrival time for joint or yaw
  // motion of the free end configuration and got stuck with a rate limit violated) pins the end
  // configuration at the closed-form choice and starts from a slower time allocation: a
  // different, much better conditioned problem whose initial guess is nearly feasible.
  EndChoice end = end_in;
  if (restart && end.map.numParams() > 0) {
    end.map.offset = end.map.config(end.p0);
    end.map.J.resize(3, 0);
    end.map.p_lower.resize(0);
    end.map.p_upper.resize(0);
    end.p0.resize(0);
  }
  NlpSetup setup;
  setup.robot = robot_;
  setup.config = cfg_;
  setup.start = req_.start;
  setup.goal = req_.goal;
  setup.final_map = end.map;
  setup.polyhedra = polys;
  CoupledNlp nlp(setup);
  const int nz = nlp.numVariables();
  Eigen::VectorXd z(nz), lb(nz), ub(nz);
  // --- initial guess: waypoints given, yaw/joints interpolated by path length, times from limits.
  std::vector<Eigen::Vector3d> pts;
  pts.push_back(req_.start.position);
  pts.insert(pts.end(), wps.begin(), wps.end());
  pts.push_back(end.body_goal);
  std::vector<double> cum(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) cum[k] = cum[k - 1] + (pts[k] - pts[k - 1]).norm();
  const double L = std::max(cum.back(), 1e-6);
  const DynamicLimits& lim = cfg_.limits;
  double T_pos = 0.0;
  for (int d = 0; d < 3; ++d) {
    double dist = 0.0;
    for (size_t k = 1; k < pts.size(); ++k) dist += std::abs(pts[k](d) - pts[k - 1](d));
    // A smooth quintic needs ~1.3x the trapezoid time for the same peak limits.
    T_pos = std::max(T_pos, 1.3 * trapezoidTime(dist, lim.v_max(d), lim.a_max(d)));
  }
  // A rest-to-rest cubic peaks at 1.5x its mean rate.
  const double T_yaw = 1.6 * std::abs(end.yaw - req_.start.yaw) / lim.yaw_rate_max;
  double T_joint = 0.0;
  for (int d = 0; d < 2; ++d) T_joint = std::max(T_joint, 1.6 * std::abs(end.theta(d) - req_.start.joints(d)) / lim.joint_rate_max(d));
  // The cost's own optimum for a straight rest-to-rest min-jerk move over L:
  // l1 * 720 L^2 / T^5 + l4 T is smallest at T = (3600 l1 L^2 / l4)^(1/6). With the paper's
  // weights it, not the limits, sets the arrival time, so start there.
  const CostWeights& wgt = cfg_.weights;
  const double T_cost = std::pow(3600.0 * wgt.jerk * L * L / wgt.time, 1.0 / 6.0);
  // Along the path: a trapezoidal speed profile that slows down at the turns (the norm limits
  // taken as the smallest per-axis ones); it also shares the time out among the segments.
  const std::vector<double> prof =
      detail::trapezoidalSegmentTimes(pts, lim.v_max.minCoeff(), lim.a_max.minCoeff());
  double prof_sum = 0.0;
  for (double t : prof) prof_sum += t;
  const bool use_prof = prof_sum > 1e-9;
  const double T_path = use_prof ? 1.3 * prof_sum : 0.0;
  const double T_total = (restart ? 1.5 : 1.0) * std::max({T_pos, T_path, T_yaw, T_joint, T_cost, 1.0});
  for (int i = 0; i < n; ++i) {
    const double share = use_prof ? prof[i] / prof_sum : (cum[i + 1] - cum[i]) / L;
    z(nlp.idxT(i)) = std::max(T_total * share, 0.2 * T_total / n);
    lb(nlp.idxT(i)) = 0.05;
    ub(nlp.idxT(i)) = 1000.0;
  }
  for (int j = 0; j + 1 < n; ++j) {
    const double f = cum[j + 1] / L;
    for (int d = 0; d < 3; ++d) {
      z(nlp.idxPos(j, d)) = pts[j + 1](d);
      lb(nlp.idxPos(j, d)) = map_.boundsMin()(d);
      ub(nlp.idxPos(j, d)) = map_.boundsMax()(d);
    }
    z(nlp.idxYaw(j)) = req_.start.yaw + f * (end.yaw - req_.start.yaw);
    lb(nlp.idxYaw(j)) = req_.start.yaw - 2 * M_PI;
    ub(nlp.idxYaw(j)) = req_.start.yaw + 2 * M_PI;
    for (int d = 0; d < 2; ++d) {
      z(nlp.idxJoint(j, d)) = req_.start.joints(d) + f * (end.theta(d) - req_.start.joints(d));
      lb(nlp.idxJoint(j, d)) = robot_.joint_min(d);
      ub(nlp.idxJoint(j, d)) = robot_.joint_max(d);
    }
  }
  const int np = end.map.numParams();
  for (int m = 0; m < np; ++m) {
    z(nlp.idxParam(m)) = end.p0(m);
    lb(nlp.idxParam(m)) = std::isfinite(end.map.p_lower(m)) ? end.map.p_lower(m) : req_.start.yaw - 2 * M_PI;
    ub(nlp.idxParam(m)) = std::isfinite(end.map.p_upper(m)) ? end.map.p_upper(m) : req_.start.yaw + 2 * M_PI;
  }

  // The start state is fixed: if its envelope already leaves the first polyhedron (faces of a
  // decomposition can lie closer than the obstacles), no trajectory in this corridor exists.
  {
    Eigen::VectorXd v0;
    nlp.sampleRows(z, {0, 0.0}, &v0, nullptr);
    const int geo = nlp.rowsPerSample(0) - CoupledNlp::kLimitRows;
    const double out0 = geo > 0 ? v0.head(geo).maxCoeff() - setup.sample_margin : 0.0;
    if (out0 > 1e-9) {
      *fail_status = PlanStatus::kNoCorridor;
      std::ostringstream w;
      w << "the robot " << (cfg_.envelope == Envelope::kSphere ? "sphere" : "hull")
        << " at the start sticks " << out0 << " m out of the corridor's first polyhedron";
      *fail_reason = w.str();
      return false;
    }
  }

  // Variable scaling: durations relative to their initial guess (seconds vary by segment);
  // lengths and angles are already of order one.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(nz);
  for (int i = 0; i < n; ++i) scale(nlp.idxT(i)) = z(nlp.idxT(i));

  if (std::getenv("AM_PLANNER_DEBUG")) std::fprintf(stderr, "[planner] initial T %.3f (pos %.2f path %.2f yaw %.2f joint %.2f cost %.2f)\n", T_total, T_pos, T_path, T_yaw, T_joint, T_cost);
  // --- samples and screening.
  const int K = 12;
  std::vector<SamplePoint> samples;
  for (int i = 0; i < n; ++i)
    for (int k = (i == 0 ? 1 : 0); k <= K; ++k) samples.push_back({i, static_cast<double>(k) / K});
  std::set<std::pair<int, int>> active;
  double max_row = 0.0;  // largest sampled row value seen by the last screen (> 0: violated)
  // A hull row (vertex k, face f) is screened in when it is within hull_slack of its face and,
  // with a dominance d > 0, within d of the vertex nearest to that face at that sample: a
  // vertex that far behind another one cannot become the binding one within a solve (the
  // attitude and yaw move little), and the dense check adds it back if it does.
  const int nv = static_cast<int>(robot_.body_vertices.size()) + 3;
  const bool poly_env = cfg_.envelope == Envelope::kPolyhedron;
  std::vector<double> face_max;
  auto screen = [&](double hull_slack, double lim_slack, double dominance, int from_sample) {
    int added = 0;
    Eigen::VectorXd vals;
    if (from_sample == 0) max_row = -1e300;
    for (int s = from_sample; s < static_cast<int>(samples.size()); ++s) {
      nlp.sampleRows(z, samples[s], &vals, nullptr);
      max_row = std::max(max_row, vals.maxCoeff());
      const int geo = nlp.rowsPerSample(samples[s].segment) - CoupledNlp::kLimitRows;
      const int nf = poly_env ? geo / nv : geo;
      face_max.assign(static_cast<size_t>(nf), -1e300);
      if (poly_env && dominance > 0.0)
        for (int r = 0; r < geo; ++r) face_max[static_cast<size_t>(r % nf)] = std::max(face_max[static_cast<size_t>(r % nf)], vals(r));
      for (int r = 0; r < vals.size(); ++r) {
        const RowKind kind = nlp.rowKind(samples[s].segment, r);
        double slack = kind == RowKind::kHull ? hull_slack : lim_slack;
        if (kind == RowKind::kJointLimit) slack = 0.3;
        if (kind == RowKind::kHull && poly_env && dominance > 0.0 && vals(r) < face_max[static_cast<size_t>(r % nf)] - dominance)
          continue;
        if (vals(r) > -slack && active.insert({s, r}).second) ++added;
      }
    }
    return added;
  };
  // Generous first screen (hull rows within 0.7 m of a face and 0.4 m of the face's nearest
  // vertex, limit rows above 15 % of the limit with the matching sign): re-solves, which
  // restart SLSQP's quasi-Newton model, cost more than the extra rows. SLSQP's work per
  // iteration grows with rows x variables^2, so the dominated vertex rows are left out.
  // (0.25 m cut more rows but let round 0 of some slaloms end 0.6 m outside the corridor,
  // and the repair rounds then ran into the time cap.)
  screen(0.7, 0.85, 0.4, 0);

  DenseCheck dc;
  const int max_rounds = 8;
  int stalls = 0;
  for (int round = 0; round < max_rounds; ++round) {
    if (remaining() <= 0.0) {
      *fail_status = PlanStatus::kTimeLimit;
      *fail_reason = "time limit of " + std::to_string(cfg_.max_solve_time_s) + " s reached";
      return false;
    }
    const auto t_nlp = Clock::now();
    const SolveOutcome so = runSlsqp(nlp, samples, active, lb, ub, scale, &z, cfg_.max_iterations, remaining());
    result_.stats.nlp_time_ms += msSince(t_nlp);
    result_.stats.iterations += so.evals;
    if (!so.error.empty()) {
      *fail_status = PlanStatus::kSolverFailure;
      *fail_reason = "solver callback failed: " + so.error;
      return false;
    }
    if (so.code == NLOPT_MAXTIME_REACHED) {
      *fail_status = PlanStatus::kTimeLimit;
      *fail_reason = "time limit of " + std::to_string(cfg_.max_solve_time_s) + " s reached in SLSQP";
      return false;
    }
    if (so.code == NLOPT_MAXEVAL_REACHED) {
      *fail_status = PlanStatus::kIterationLimit;
      *fail_reason = "SLSQP reached its evaluation limit of " + std::to_string(cfg_.max_iterations);
      return false;
    }
    if (so.code < 0 && so.code != NLOPT_ROUNDOFF_LIMITED) {
      *fail_status = PlanStatus::kSolverFailure;
      *fail_reason = std::string("SLSQP failed: ") + nloptResultText(so.code);
      // Infeasible linearisations usually mean the corridor is too tight: let the caller
      // retry with more segments.
      return false;
    }
    // Re-choose the rows: add near-active ones at the samples, then refine where the dense
    // check finds the continuous trajectory violating between samples.
    const int added_screen = screen(0.05, 0.1, 0.0, 0);
    dc = nlp.denseCheck(z, 0.01);
    if (std::getenv("AM_PLANNER_DEBUG"))
      std::fprintf(stderr, "[planner] n=%d round %d: code %d evals %d rows %zu -> +%d rows, dense viol %.3g clr %.3g T %.3f\n", n,
                   round, static_cast<int>(so.code), so.evals, active.size(), added_screen, dc.max_violation,
                   dc.min_clearance, z.head(n).sum());
    int added_dense = 0;
    if (dc.max_violation > 1e-3 || dc.min_clearance < cfg_.safety_margin) {
      const int before = static_cast<int>(samples.size());
      for (const auto& w : dc.worst) {
        bool dup = false;
        for (const auto& s : samples) dup = dup || (s.segment == w.segment && std::abs(s.fraction - w.fraction) < 1e-9);
        if (!dup) samples.push_back(w);
      }
      added_dense = screen(0.05, 0.1, 0.0, before);
      ++result_.stats.refinements;
    }
    // Rows added while strictly satisfied do not change a KKT point, so re-solve only when
    // a sampled row or the dense check is actually violated.
    const bool violated = dc.max_violation > 1e-3 || dc.min_clearance < cfg_.safety_margin || max_row > 1e-6;
    if (std::getenv("AM_PLANNER_DEBUG")) {
      Eigen::VectorXd vals;
      for (size_t s = 0; s < samples.size(); ++s) {
        nlp.sampleRows(z, samples[s], &vals, nullptr);
        for (int r = 0; r < vals.size(); ++r)
          if (vals(r) > 1e-6)
            std::fprintf(stderr, "  violated: sample %zu (seg %d frac %.3f) row %d kind %d value %.4f active %d\n", s,
                         samples[s].segment, samples[s].fraction, r, static_cast<int>(nlp.rowKind(samples[s].segment, r)),
                         vals(r), static_cast<int>(active.count({static_cast<int>(s), r})));
      }
      for (const auto& w : dc.worst) std::fprintf(stderr, "  dense worst: seg %d frac %.4f\n", w.segment, w.fraction);
    }
    if (!violated) break;
    // Only the sampled rows are short, by less than their extra inner margin (sample_margin),
    // while the continuous trajectory itself keeps the required clearance and limits: that
    // is what verify() and the exact audit certify, so let them decide instead of failing
    // (e.g. an EE goal deep in a recess, where SLSQP stalls microns short of the extra margin).
    const bool dense_ok = dc.max_violation <= 1e-3 && dc.min_clearance >= cfg_.safety_margin;
    if (added_screen == 0 && added_dense == 0 && dense_ok) break;
    // SLSQP sometimes stops (ftol) on a slightly infeasible point; a restart from there,
    // with a fresh quasi-Newton model, usually repairs it. Give up after two such stalls.
    if (added_screen == 0 && added_dense == 0 && ++stalls < 2) continue;
    if (added_screen == 0 && added_dense == 0) {
      *fail_status = PlanStatus::kSolverFailure;
      std::ostringstream w;
      w << "SLSQP ended infeasible (max normalised violation " << dc.max_violation << ", min clearance "
        << dc.min_clearance << " m)";
      *fail_reason = w.str();
      return false;
    }
    if (round == max_rounds - 1) {
      *fail_status = PlanStatus::kSolverFailure;
      *fail_reason = "constraint refinement did not settle in " + std::to_string(max_rounds) + " rounds";
      return false;
    }
  }
  const std::string bad = verify(nlp, z, &dc);
  if (!bad.empty()) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = "final verification failed: " + bad;
    return false;
  }
  result_.trajectory = nlp.trajectory(z);
  result_.stats.segments = n;
  nlp.cost(z, nullptr, &result_.stats.cost_x, &result_.stats.cost_psi, &result_.stats.cost_theta);
  result_.stats.arrival_time_s = result_.trajectory.duration();
  result_.stats.path_length_m = dc.path_length;
  result_.stats.min_clearance_m = dc.min_clearance;
  result_.stats.max_violation = std::max(0.0, dc.max_violation);
  return true;
}

std::string PlanRun::auditResult(const CoupledTrajectory& traj, TrajectoryAudit* audit) const {
  AuditGeometry geo;
  geo.boxes = map_.boxes();
  geo.map = &map_;
  *audit = auditTrajectory(robot_, cfg_.limits, req_, traj, geo, 0.01);
  return audit->firstViolation(cfg_.audit);
}

PlanResult PlanRun::run() {
  const std::string cfg_err = cfg_.validate();
  if (!cfg_err.empty()) return fail(PlanStatus::kInvalidRequest, "planner config: " + cfg_err);
  const std::string rob_err = robot_.validate();
  if (!rob_err.empty()) return fail(PlanStatus::kInvalidRequest, "robot config: " + rob_err);
  const std::string req_err = checkRequest();
  if (!req_err.empty()) return fail(PlanStatus::kInvalidRequest, req_err);
  const StartState& st = req_.start;
  if (!map_.inBounds(st.position)) return fail(PlanStatus::kStartInCollision, "start " + vecStr(st.position) + " is outside the map");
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
      return fail(PlanStatus::kStartInCollision, w.str());
    }
    // Exact: the rotated start hull against the voxel cubes (and the boxes themselves).
    std::vector<Eigen::Vector3d> hull0;
    for (const auto& v : robotHullVerticesBody(robot_, st.joints)) hull0.push_back(st.position + R0 * v);
    Eigen::Vector3d hit;
    const double sep0 = hullMapSeparation(hull0, map_, 1e-9, &hit);
    if (sep0 < 0.0) {
      std::ostringstream w;
      w.precision(3);
      w << "robot hull at the start meets the occupied voxel at " << vecStr(hit) << " (depth " << -sep0 << " m)";
      return fail(PlanStatus::kStartInCollision, w.str());
    }
    for (const auto& b : map_.boxes())
      if (hullBoxSeparation(hull0, b) < 0.0)
        return fail(PlanStatus::kStartInCollision, "robot hull at the start meets the obstacle box " + vecStr(b.min) + " .. " +
                                                       vecStr(b.max));
    if (cfg_.envelope == Envelope::kSphere && map_.distanceToObstacle(st.position, cfg_.sphere_radius + 0.5) < cfg_.sphere_radius)
      return fail(PlanStatus::kStartInCollision, "the sphere envelope (radius " + std::to_string(cfg_.sphere_radius) +
                                                     " m) at the start meets an obstacle");
  }
  if (!map_.inBounds(req_.goal.position))
    return fail(PlanStatus::kGoalOutOfWorkspace, "end-effector goal " + vecStr(req_.goal.position) + " is outside the map");
  if (map_.isOccupied(req_.goal.position))
    return fail(PlanStatus::kGoalInCollision, "end-effector goal " + vecStr(req_.goal.position) + " is inside an obstacle");
  const EndChoice end = chooseEnd();
  if (end.status != PlanStatus::kSuccess) return fail(end.status, end.reason);

  // Corridor from the body start to the body goal; keep the start and goal hulls inside.
  am_mapping::CorridorRequest creq;
  creq.start = st.position;
  creq.goal = end.body_goal;
  {
    const Eigen::Matrix3d R0 = attitudeFromFlatOutputs(st.acceleration, st.yaw);
    for (const auto& v : robotHullVerticesBody(robot_, st.joints)) creq.start_keep_points.push_back(st.position + R0 * v);
    const Eigen::Matrix3d RT = rotZ(end.yaw);
    for (const auto& v : robotHullVerticesBody(robot_, end.theta)) creq.goal_keep_points.push_back(end.body_goal + RT * v);
    creq.goal_keep_points.push_back(req_.goal.position);
  }
  const auto t_c = Clock::now();
  // Search clearances from generous to tight (searchClearances()): a tighter search admits
  // narrower openings, the polyhedra then decide whether the hull fits.
  const std::vector<double> clearances = searchClearances(robot_, cfg_, st.joints, map_.resolution());
  for (const double clearance : clearances) {
    const auto builder = builders_->get(clearance);
    ++result_.stats.corridor_attempts;
    result_.stats.search_clearance_m = clearance;
    // A moving start (in-flight replan): the first polyhedron must also hold where the robot
    // is about to be, or its faces may touch the start hull on the side it is moving to,
    // leaving SLSQP no feasible way to continue the motion. Keep the hull along the current
    // motion (0.15-0.45 s ahead) in the first polyhedron too; planes are still placed only at
    // obstacle voxels, so this never admits an obstacle. Without these points if that fails.
    bool predicted = false;
    if (st.velocity.norm() > 1e-3) {
      am_mapping::CorridorRequest q = creq;
      const Eigen::Matrix3d R0 = attitudeFromFlatOutputs(st.acceleration, st.yaw);
      for (double tau : {0.15, 0.3, 0.45}) {
        const Eigen::Vector3d p = st.position + st.velocity * tau + 0.5 * st.acceleration * tau * tau;
        if (!map_.inBounds(p)) break;
        const Eigen::Vector2d th = (st.joints + st.joint_rates * tau).cwiseMax(robot_.joint_min).cwiseMin(robot_.joint_max);
        for (const auto& v : robotHullVerticesBody(robot_, th)) q.start_keep_points.push_back(p + R0 * v);
      }
      result_.corridor = builder->build(map_, q);
      predicted = result_.corridor.ok();
    }
    if (!predicted) result_.corridor = builder->build(map_, creq);
    const auto cs = result_.corridor.status;
    // Only what a tighter search can change is retried (not bounds, time-outs, the time cap).
    if (result_.corridor.ok() || cs == am_mapping::CorridorStatus::kTimeout || cs == am_mapping::CorridorStatus::kStartOutOfBounds ||
        cs == am_mapping::CorridorStatus::kGoalOutOfBounds || remaining() <= 0.0)
      break;
  }
  result_.stats.corridor_time_ms = msSince(t_c);
  if (!result_.corridor.ok()) {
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
    return fail(ps, std::string("corridor: ") + am_mapping::toString(cs) + ": " + result_.corridor.reason + tried);
  }
  std::vector<am_mapping::Polyhedron> polys = result_.corridor.polyhedra;
  if (polys.empty()) return fail(PlanStatus::kNoCorridor, "corridor builder returned no polyhedra");
  // Interior waypoints: inside the overlap of consecutive polyhedra, near the path.
  std::vector<Eigen::Vector3d> wps;
  const auto& path = result_.corridor.path;
  for (size_t j = 0; j + 1 < polys.size(); ++j) {
    Eigen::Vector3d ref = 0.5 * (polys[j].seed + polys[j + 1].seed);
    if (result_.corridor.junctions.size() == polys.size() - 1) ref = result_.corridor.junctions[j];
    else if (path.size() == polys.size() + 1) ref = path[j + 1];
    wps.push_back(overlapPoint(polys[j], polys[j + 1], ref, 0.7));
  }
  PlanStatus fs = PlanStatus::kSolverFailure;
  std::string fr;
  for (int extra = 0; extra <= cfg_.max_extra_segments; ++extra) {
    bool solved = solveOnCorridor(polys, wps, end, false, &fs, &fr);
    bool restarted = false;
    if (!solved && fs == PlanStatus::kSolverFailure && remaining() > 0.0) {
      // Same segments, different start: end configuration pinned, slower time allocation.
      PlanStatus fs2 = PlanStatus::kSolverFailure;
      std::string fr2;
      solved = solveOnCorridor(polys, wps, end, true, &fs2, &fr2);
      restarted = true;
      if (!solved && fs2 != PlanStatus::kSolverFailure) {
        fs = fs2;
        fr = fr2;
      }
    }
    // Only an audited trajectory is a success. A finding (the corridor or the sampled rows let
    // the hull come closer to the true geometry than cfg_.audit.separation_m) is repaired by
    // re-solving with the safety margin raised by the shortfall plus a centimetre, at most
    // twice; then it is a failure that names the violation.
    const double base_margin = cfg_.safety_margin;
    for (int repair = 0; solved; ++repair) {
      const auto t_audit = Clock::now();
      const std::string bad = auditResult(result_.trajectory, &result_.stats.audit);
      result_.stats.audit_time_ms += msSince(t_audit);
      result_.stats.audit_violation = bad;
      if (bad.empty()) break;
      solved = false;
      fs = PlanStatus::kSolverFailure;
      fr = bad;
      if (repair >= 2 || remaining() <= 0.0) break;
      const TrajectoryAudit& au = result_.stats.audit;
      const double depth =
          std::max(0.0, cfg_.audit.separation_m - std::min(au.min_box_separation_m, au.min_voxel_separation_m));
      cfg_.safety_margin += depth + 0.01;
      ++result_.stats.audit_repairs;
      PlanStatus fs2 = PlanStatus::kSolverFailure;
      std::string fr2;
      solved = solveOnCorridor(polys, wps, end, restarted, &fs2, &fr2);
      if (!solved) fr = bad + "; re-solve with safety margin " + std::to_string(cfg_.safety_margin) + " m failed: " + fr2;
    }
    cfg_.safety_margin = base_margin;
    if (solved) {
      result_.status = PlanStatus::kSuccess;
      result_.reason = extra == 0 ? "ok" : "ok after adding " + std::to_string(extra) + " segment(s)";
      if (restarted) result_.reason += " (restarted with the end configuration pinned)";
      if (result_.stats.audit_repairs > 0)
        result_.reason += " (audit repaired with " + std::to_string(result_.stats.audit_repairs) + " re-solve(s))";
      result_.stats.total_time_ms = msSince(t0_);
      return result_;
    }
    if (!fr.empty() && fr.rfind("audit:", 0) == 0) break;  // the audit's finding is the answer
    if (fs == PlanStatus::kTimeLimit || fs == PlanStatus::kNoCorridor || remaining() <= 0.0) break;
    // Paper's remedy for infeasibility: more segments. Split the longest piece of the
    // waypoint polyline in two (both halves keep its polyhedron).
    std::vector<Eigen::Vector3d> pts;
    pts.push_back(st.position);
    pts.insert(pts.end(), wps.begin(), wps.end());
    pts.push_back(end.body_goal);
    size_t longest = 0;
    for (size_t k = 1; k + 1 < pts.size() + 0; ++k)
      if ((pts[k + 1] - pts[k]).norm() > (pts[longest + 1] - pts[longest]).norm()) longest = k;
    polys.insert(polys.begin() + static_cast<long>(longest), polys[longest]);
    wps.insert(wps.begin() + static_cast<long>(longest), 0.5 * (pts[longest] + pts[longest + 1]));
  }
  if (fs == PlanStatus::kSolverFailure && cfg_.max_extra_segments > 0)
    fr += " (also with up to " + std::to_string(cfg_.max_extra_segments) + " extra segments)";
  return fail(fs, fr);
}

}  // namespace

PlanResult CoupledPlanner::plan(const PlanRequest& request, const am_mapping::OccupancyMap& map) const {
  try {
    return PlanRun(robot_, config_, request, map, corridor_builders_.get()).run();
  } catch (const std::exception& e) {
    PlanResult r;
    r.status = PlanStatus::kSolverFailure;
    r.reason = std::string("internal error: ") + e.what();
    return r;
  }
}

}  // namespace am_planning
