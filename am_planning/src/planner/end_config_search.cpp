#include "am_planning/planner/end_config_search.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "planner_internal.h"

namespace am_planning {

std::string EndConfigSearchConfig::validate() const {
  std::ostringstream why;
  if (restarts < 1) why << "restarts " << restarts << " must be >= 1";
  else if (!(direction_tol > 0.0 && direction_tol < 1e-2)) why << "direction_tol " << direction_tol << " must be in (0, 0.01)";
  else if (!(yaw_weight >= 0.0)) why << "yaw_weight " << yaw_weight << " must be >= 0";
  else if (max_evaluations < 10) why << "max_evaluations " << max_evaluations << " must be >= 10";
  else if (!joint_reference.allFinite()) why << "joint_reference must be finite";
  return why.str();
}

namespace {

/// The search over u = [yaw, q_1 .. q_N]: objective, direction rows and the check of a result.
class Search {
 public:
  Search(const ArmChain& chain, const EeGoal& goal, double yaw_hint, const EndConfigSearchConfig& cfg)
      : chain_(chain), goal_(goal), hint_(yaw_hint), cfg_(cfg), n_(chain.dof() + 1) {
    const Eigen::Vector3d d = goal.direction.normalized();
    e1_ = d.unitOrthogonal();
    e2_ = d.cross(e1_);
  }
  int size() const { return n_; }
  double lower(int i) const { return i == 0 ? hint_ - M_PI : chain_.joints[static_cast<size_t>(i - 1)].lower; }
  double upper(int i) const { return i == 0 ? hint_ + M_PI : chain_.joints[static_cast<size_t>(i - 1)].upper; }

  /// The joint reference (default mid-limits) of joint i = 1..N.
  double reference(int i) const {
    return cfg_.joint_reference.size() == n_ - 1 ? cfg_.joint_reference(i - 1) : 0.5 * (lower(i) + upper(i));
  }
  /// Joints near their reference (each normalised by its half range), yaw near the hint.
  double objective(const double* u, double* grad) const {
    double f = cfg_.yaw_weight * (u[0] - hint_) * (u[0] - hint_);
    if (grad) grad[0] = 2.0 * cfg_.yaw_weight * (u[0] - hint_);
    for (int i = 1; i < n_; ++i) {
      const double half = 0.5 * (upper(i) - lower(i));
      const double e = (u[i] - reference(i)) / half;
      f += e * e;
      if (grad) grad[i] = 2.0 * e / half;
    }
    return f;
  }

  /// The approach direction in the world at hover, a = Rz(yaw) a_B(q), and d a / d u (3 x n).
  /// SLSQP asks for the equality and the inequality rows at the same point one after the other:
  /// the last point's chain evaluation is kept for the second call.
  const Eigen::Vector3d& approach(const double* u, const Eigen::Matrix3Xd** da) const {
    const Eigen::Map<const Eigen::VectorXd> uv(u, n_);
    if (!(cached_u_.size() == n_ && cached_u_ == uv && (cached_da_ || !da))) {
      const ChainPoints p = chain_.evaluate(uv.tail(n_ - 1), da != nullptr);
      const Eigen::Matrix3d Rz = detail::rotZ(u[0]);
      a_ = Rz * p.approach;
      if (da) {
        da_.resize(3, n_);
        da_.col(0) = Eigen::Vector3d::UnitZ().cross(a_);  // the yaw turns a about the world z axis
        if (n_ > 1) da_.rightCols(n_ - 1) = Rz * p.approach_dq;
      }
      cached_u_ = uv;
      cached_da_ = da != nullptr;
    }
    if (da) *da = &da_;
    return a_;
  }

  /// Fixed: [e1 . a, e2 . a] = 0 (equalities) and 0.5 - a . a_ed <= 0; range: the six bounds.
  void rows(const double* u, double* eq, double* eq_grad, double* ineq, double* ineq_grad) const {
    const Eigen::Matrix3Xd* dap = nullptr;
    const Eigen::Vector3d a = approach(u, (eq_grad || ineq_grad) ? &dap : nullptr);
    const Eigen::Matrix3Xd& da = dap ? *dap : da_;
    if (goal_.mode == DirectionMode::kFixed) {
      const Eigen::Vector3d d = goal_.direction.normalized();
      if (eq) eq[0] = e1_.dot(a), eq[1] = e2_.dot(a);
      if (ineq) ineq[0] = 0.5 - d.dot(a);
      for (int i = 0; i < n_; ++i) {
        if (eq_grad) eq_grad[i] = e1_.dot(da.col(i)), eq_grad[n_ + i] = e2_.dot(da.col(i));
        if (ineq_grad) ineq_grad[i] = -d.dot(da.col(i));
      }
      return;
    }
    for (int c = 0; c < 3; ++c) {
      if (ineq) ineq[2 * c] = a(c) - goal_.direction_max(c), ineq[2 * c + 1] = goal_.direction_min(c) - a(c);
      for (int i = 0; ineq_grad && i < n_; ++i)
        ineq_grad[(2 * c) * n_ + i] = da(c, i), ineq_grad[(2 * c + 1) * n_ + i] = -da(c, i);
    }
  }

  /// The direction error of u (fixed: |a - a_ed|; range: the largest excess; none: 0), or
  /// infinity when u leaves the joint limits.
  double error(const std::vector<double>& u) const {
    for (int i = 1; i < n_; ++i)
      if (u[static_cast<size_t>(i)] < lower(i) - 1e-12 || u[static_cast<size_t>(i)] > upper(i) + 1e-12)
        return std::numeric_limits<double>::infinity();
    const Eigen::Vector3d a = approach(u.data(), nullptr);
    if (goal_.mode == DirectionMode::kFixed) return (a - goal_.direction.normalized()).norm();
    if (goal_.mode == DirectionMode::kRange)
      return std::max(0.0, std::max((a - goal_.direction_max).maxCoeff(), (goal_.direction_min - a).maxCoeff()));
    return 0.0;
  }

  const ArmChain& chain() const { return chain_; }
  const EeGoal& goal() const { return goal_; }

 private:
  const ArmChain& chain_;
  const EeGoal& goal_;
  const double hint_;
  const EndConfigSearchConfig& cfg_;
  const int n_;
  Eigen::Vector3d e1_, e2_;  // orthonormal, both orthogonal to a_ed
  // approach()'s last point and its results.
  mutable Eigen::VectorXd cached_u_;
  mutable bool cached_da_{false};
  mutable Eigen::Vector3d a_;
  mutable Eigen::Matrix3Xd da_;
};

double objectiveCb(unsigned, const double* u, double* grad, void* data) {
  return static_cast<const Search*>(data)->objective(u, grad);
}
void equalityCb(unsigned, double* result, unsigned, const double* u, double* grad, void* data) {
  static_cast<const Search*>(data)->rows(u, result, grad, nullptr, nullptr);
}
void inequalityCb(unsigned, double* result, unsigned, const double* u, double* grad, void* data) {
  static_cast<const Search*>(data)->rows(u, nullptr, nullptr, result, grad);
}

/// One SLSQP run from *u; returns its evaluations (0 when NLopt refused to start).
int runOnce(const Search& search, const EndConfigSearchConfig& cfg, std::vector<double>* u) {
  const unsigned n = static_cast<unsigned>(search.size());
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  std::vector<double> lb(n), ub(n);
  for (unsigned i = 0; i < n; ++i) lb[i] = search.lower(static_cast<int>(i)), ub[i] = search.upper(static_cast<int>(i));
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  // The callbacks never throw: the chain's size matches u by construction.
  nlopt_set_min_objective(opt, objectiveCb, const_cast<Search*>(&search));
  const DirectionMode mode = search.goal().mode;
  if (mode == DirectionMode::kFixed) {
    const double eq_tol[2] = {1e-12, 1e-12}, in_tol[1] = {1e-12};
    nlopt_add_equality_mconstraint(opt, 2, equalityCb, const_cast<Search*>(&search), eq_tol);
    nlopt_add_inequality_mconstraint(opt, 1, inequalityCb, const_cast<Search*>(&search), in_tol);
  } else if (mode == DirectionMode::kRange) {
    const std::vector<double> in_tol(6, 1e-12);
    nlopt_add_inequality_mconstraint(opt, 6, inequalityCb, const_cast<Search*>(&search), in_tol.data());
  }
  nlopt_set_xtol_rel(opt, 1e-10);
  nlopt_set_ftol_rel(opt, 1e-10);
  nlopt_set_maxeval(opt, cfg.max_evaluations);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt, u->data(), &f);
  const int evals = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  return code == NLOPT_INVALID_ARGS || code == NLOPT_OUT_OF_MEMORY ? 0 : evals;
}

}  // namespace

EndConfigResult searchEndConfiguration(const ArmChain& chain, const EeGoal& goal, double yaw_hint,
                                       const EndConfigSearchConfig& cfg) {
  EndConfigResult res;
  const std::string bad = cfg.validate().empty() ? chain.validate() : cfg.validate();
  if (!bad.empty() || !std::isfinite(yaw_hint) || !goal.position.allFinite()) {
    res.reason = bad.empty() ? "the goal position or the yaw hint is not finite" : bad;
    return res;
  }
  const Search search(chain, goal, yaw_hint, cfg);
  const int n = search.size();
  std::mt19937 rng(cfg.seed);
  std::vector<double> best;
  double best_cost = std::numeric_limits<double>::infinity(), best_error = std::numeric_limits<double>::infinity();
  for (int r = 0; r < cfg.restarts; ++r) {
    std::vector<double> u(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double lo = search.lower(i), hi = search.upper(i);
      u[static_cast<size_t>(i)] = r == 0 ? (i == 0 ? yaw_hint : search.reference(i)) : std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    res.evaluations += runOnce(search, cfg, &u);
    const double err = search.error(u);
    best_error = std::min(best_error, err);
    const double cost = search.objective(u.data(), nullptr);
    if (err <= cfg.direction_tol && cost < best_cost) best = u, best_cost = cost;
  }
  if (best.empty()) {
    std::ostringstream why;
    why << "no configuration within the joint limits gives the end-effector direction (smallest error " << best_error
        << " after " << cfg.restarts << " starts)";
    res.reason = why.str();
    return res;
  }
  res.found = true;
  res.yaw = best[0];
  res.joints = Eigen::Map<const Eigen::VectorXd>(best.data() + 1, n - 1);
  res.comfort_cost = best_cost;
  res.direction_error = search.error(best);
  res.body_position = goal.position - detail::rotZ(res.yaw) * chain.evaluate(res.joints).points.back();
  return res;
}

}  // namespace am_planning
