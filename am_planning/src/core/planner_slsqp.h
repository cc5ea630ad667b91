// Planner stage 4b (private): the NLopt SLSQP plumbing of the reduced NLP, one solve over a
// chosen set of sampled constraint rows (planner_slsqp.cpp).
#pragma once

#include <nlopt.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "am_planning/coupled_nlp.h"

namespace am_planning::detail {

/// Text of an NLopt result code. Our own: nlopt_result_to_string() only exists from NLopt
/// 2.6.2 on, and nlopt.h has no version macro to test for it (Noetic ships 2.6.1).
const char* nloptResultText(nlopt_result code);

struct SolveOutcome {
  nlopt_result code{NLOPT_FAILURE};
  int evals{0};
  std::string error;
};

/// One SLSQP run from *z (clamped to [lb, ub]) on the rows `active` ((sample, local row)
/// pairs) plus the terminal rows; the solver sees z ./ scale. *z gets the last iterate.
SolveOutcome runSlsqp(CoupledNlp& nlp, const std::vector<SamplePoint>& samples, const std::set<std::pair<int, int>>& active,
                      const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, const Eigen::VectorXd& scale,
                      Eigen::VectorXd* z, int max_evals, double max_time_s);

}  // namespace am_planning::detail
