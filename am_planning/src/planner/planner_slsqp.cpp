// Planner stage 4b: the NLopt SLSQP plumbing. The solve context, the objective and constraint
// callbacks (scaled variables, sampled rows grouped by sample, terminal rows; exceptions stop
// the solver instead of crossing NLopt's C frames) and one SLSQP run.
#include "planner_slsqp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace am_planning::detail {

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

namespace {

struct ActiveRow {
  int sample;
  int row;
};

struct SolveContext {
  CoupledNlp* nlp{nullptr};
  SlsqpScaling scaling;
  Eigen::VectorXd zOf(const double* x, unsigned n) const { return scaling.toZ(Eigen::Map<const Eigen::VectorXd>(x, n)); }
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
    const Eigen::VectorXd z = ctx->zOf(x, n);
    Eigen::VectorXd g;
    const double f = ctx->nlp->cost(z, grad ? &g : nullptr) / ctx->scaling.objective_scale;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = g.cwiseProduct(ctx->scaling.dzdu(z)) / ctx->scaling.objective_scale;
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
    const Eigen::VectorXd z = ctx->zOf(x, n);
    const Eigen::RowVectorXd dzdu = ctx->scaling.dzdu(z).transpose();
    Eigen::VectorXd& vals = ctx->vals;  // persistent: no allocation per sample group
    Eigen::MatrixXd& jac = ctx->jac;
    unsigned r = 0;
    for (const auto& [s, rows] : ctx->groups) {
      ctx->nlp->sampleRows(z, (*ctx->samples)[s], &vals, grad ? &jac : nullptr, &rows);
      for (size_t i = 0; i < rows.size(); ++i) {
        result[r] = vals(rows[i]);
        if (grad)
          Eigen::Map<Eigen::RowVectorXd>(grad + static_cast<size_t>(r) * n, n) =
              jac.row(static_cast<int>(i)).cwiseProduct(dzdu);
        ++r;
      }
    }
    const int mt = ctx->nlp->numTerminalRows();
    if (mt > 0) {
      ctx->nlp->terminalRows(z, &vals, grad ? &jac : nullptr);
      for (int k = 0; k < mt; ++k, ++r) {
        result[r] = vals(k);
        if (grad)
          Eigen::Map<Eigen::RowVectorXd>(grad + static_cast<size_t>(r) * n, n) = jac.row(k).cwiseProduct(dzdu);
      }
    }
    (void)m;
  } catch (const std::exception& e) {
    ctx->error = e.what();
    nlopt_force_stop(ctx->opt);
    for (unsigned r = 0; r < m; ++r) result[r] = 1e6;
  }
}

}  // namespace

Eigen::VectorXd SlsqpScaling::toZ(const Eigen::VectorXd& u) const {
  Eigen::VectorXd z = u.cwiseProduct(scale);
  for (int i = 0; i < log_entries; ++i) z(i) = scale(i) * std::exp(u(i));
  return z;
}

Eigen::VectorXd SlsqpScaling::toU(const Eigen::VectorXd& z) const {
  Eigen::VectorXd u = z.cwiseQuotient(scale);
  for (int i = 0; i < log_entries; ++i) u(i) = std::log(z(i) / scale(i));
  return u;
}

Eigen::VectorXd SlsqpScaling::dzdu(const Eigen::VectorXd& z) const {
  Eigen::VectorXd d = scale;
  for (int i = 0; i < log_entries; ++i) d(i) = z(i);
  return d;
}

SolveOutcome runSlsqp(CoupledNlp& nlp, const std::vector<SamplePoint>& samples, const std::set<std::pair<int, int>>& active,
                      const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, const SlsqpScaling& scaling,
                      Eigen::VectorXd* z, int max_evals, double max_time_s, double ftol_rel) {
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
  ctx.scaling = scaling;
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  ctx.opt = opt;
  const Eigen::VectorXd lbu = scaling.toU(lb), ubu = scaling.toU(ub);
  nlopt_set_lower_bounds(opt, lbu.data());
  nlopt_set_upper_bounds(opt, ubu.data());
  nlopt_set_min_objective(opt, objectiveCb, &ctx);
  if (m > 0) {
    std::vector<double> tol(m, 1e-7);
    nlopt_add_inequality_mconstraint(opt, m, constraintCb, &ctx, tol.data());
  }
  nlopt_set_ftol_rel(opt, ftol_rel);
  nlopt_set_xtol_rel(opt, 1e-6);
  nlopt_set_maxeval(opt, std::max(1, max_evals));
  nlopt_set_maxtime(opt, std::max(1e-3, max_time_s));
  for (int i = 0; i < z->size(); ++i) (*z)(i) = std::clamp((*z)(i), lb(i), ub(i));
  Eigen::VectorXd u = scaling.toU(*z);
  double f = 0.0;
  out.code = nlopt_optimize(opt, u.data(), &f);
  *z = scaling.toZ(u);
  out.evals = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  out.error = ctx.error;
  return out;
}

}  // namespace am_planning::detail
