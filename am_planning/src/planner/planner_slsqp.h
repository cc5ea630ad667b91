// Planner stage 4b (private): the NLopt SLSQP plumbing of the reduced NLP, one solve over a
// chosen set of sampled constraint rows (planner_slsqp.cpp).
#pragma once

#include <nlopt.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "am_planning/planner/coupled_nlp.h"

namespace am_planning::detail {

/// Text of an NLopt result code. Our own: nlopt_result_to_string() only exists from NLopt
/// 2.6.2 on, and nlopt.h has no version macro to test for it (Noetic ships 2.6.1).
const char* nloptResultText(nlopt_result code);

struct SolveOutcome {
  nlopt_result code{NLOPT_FAILURE};
  int evals{0};
  std::string error;
};

/// The variables the solver sees, u, of order one in every entry: z = scale .* u, except the
/// first log_entries (the positive durations), z = scale .* exp(u). The objective is divided by
/// objective_scale.
struct SlsqpScaling {
  Eigen::VectorXd scale;
  int log_entries{0};
  double objective_scale{1.0};
  Eigen::VectorXd toZ(const Eigen::VectorXd& u) const;
  Eigen::VectorXd toU(const Eigen::VectorXd& z) const;  ///< z's log entries must be > 0
  Eigen::VectorXd dzdu(const Eigen::VectorXd& z) const;  ///< diagonal of dz/du at z
};

/// One SLSQP run from *z (clamped to [lb, ub]) on the rows `active` ((sample, local row)
/// pairs) plus the terminal rows; the solver sees u (see SlsqpScaling). *z gets the last iterate.
/// ftol_rel: relative cost change that ends the run; 1e-4 by default, as the last digits of an
/// optimum are worth less than the evaluations they take (1e-5 took about twice as many for a
/// T shorter by under 1.5 %).
SolveOutcome runSlsqp(CoupledNlp& nlp, const std::vector<SamplePoint>& samples, const std::set<std::pair<int, int>>& active,
                      const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, const SlsqpScaling& scaling,
                      Eigen::VectorXd* z, int max_evals, double max_time_s, double ftol_rel = 1e-4);

}  // namespace am_planning::detail
