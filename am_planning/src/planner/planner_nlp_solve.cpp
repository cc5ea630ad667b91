// Planner stage 4a: one coupled NLP (PlanRun::solveNlp) over a run of corridor segments. The
// variables and their bounds, the start check against the first polyhedron, the variable
// scaling, row screening at the samples, SLSQP rounds with re-screening and dense refinement,
// and the final verification (verify(), planner_solve.cpp).
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "planner_internal.h"
#include "planner_slsqp.h"

namespace am_planning::detail {

/// One solveNlp() call: the NLP, its variables and bounds (set up by the constructor), the
/// samples and the screened (active) rows; solve() runs the steps in order.
class PlanRun::NlpSolve {
 public:
  NlpSolve(PlanRun& run, const NlpProblem& prob, const EndChoice& end);
  bool solve(NlpSolution* sol, PlanStatus* fail_status, std::string* fail_reason);

 private:
  enum class RoundEnd { kConverged, kAgain, kFailed };
  static constexpr int kMaxRounds = 8;

  NlpSetup setupFor(const NlpProblem& prob, const EndChoice& end) const;
  void initVariables();
  bool startOutsideCorridor(PlanStatus* fail_status, std::string* fail_reason);
  SlsqpScaling scaling();
  void initSamples();
  /// Adds to the active rows those of samples[from_sample..] near enough to binding (see
  /// initSamples()); returns how many were added. Sets max_row_ when from_sample == 0.
  int screen(double hull_slack, double lim_slack, double dominance, int from_sample);
  /// At the samples on the segment ends (the waypoints), adds for every face without a
  /// screened row there the row of its nearest vertex; returns how many were added.
  int guardSegmentEnds();
  bool rounds(PlanStatus* fail_status, std::string* fail_reason);
  SolveOutcome slsqp();
  /// True (and the failure set) when SLSQP's exit code ends the solve.
  bool solverStopped(const SolveOutcome& so, PlanStatus* fail_status, std::string* fail_reason) const;
  /// The dense check's worst instants as new samples, and their rows screened; returns the
  /// rows added (0 when the dense check passes).
  int refineDense();
  /// After a round's re-screening: done, another round, or a failure (set).
  RoundEnd roundEnd(int round, bool rows_added, PlanStatus* fail_status, std::string* fail_reason);
  void diagnoseViolations();
  bool finish(NlpSolution* sol, PlanStatus* fail_status, std::string* fail_reason);

  PlanRun& run_;
  const NlpProblem& prob_;
  const EndChoice& end_;
  const int n_;  ///< segments
  CoupledNlp nlp_;
  const int nz_;
  Eigen::VectorXd z_, lb_, ub_;
  SlsqpScaling scale_;
  std::vector<SamplePoint> samples_;
  std::set<std::pair<int, int>> active_;
  double max_row_{0.0};  ///< largest sampled row value seen by the last screen (> 0: violated)
  const int nv_;         ///< hull vertices (rows per face at a sample)
  const bool poly_env_;
  std::vector<double> face_max_;
  DenseCheck dc_;
  // NLopt 2.6.1's SLSQP also stops on the cost tolerance at an infeasible iterate; after a
  // round that ended infeasible, the next one runs with a much tighter tolerance so that it
  // keeps going until the constraints are met.
  double ftol_rel_{1e-4};
  int stalls_{0};
};

PlanRun::NlpSolve::NlpSolve(PlanRun& run, const NlpProblem& prob, const EndChoice& end)
    : run_(run),
      prob_(prob),
      end_(end),
      n_(static_cast<int>(prob.polys.size())),
      nlp_(setupFor(prob, end)),
      nz_(nlp_.numVariables()),
      z_(nz_),
      lb_(nz_),
      ub_(nz_),
      nv_(static_cast<int>(run.robot_.body_vertices.size()) + run.robot_.dof() + 1),
      poly_env_(run.cfg_.envelope == Envelope::kPolyhedron) {
  initVariables();
}

NlpSetup PlanRun::NlpSolve::setupFor(const NlpProblem& prob, const EndChoice& end) const {
  NlpSetup setup = run_.nlpSetup(prob.head, prob.polys);
  if (!prob.window_end) setup.final_map = end.map;
  setup.window_end = prob.window_end;
  if (run_.cfg_.weights.heading > 0.0)
    setup.heading_ref = headingReferences(prob.head.position, prob.head.yaw, prob.waypoints);
  return setup;
}

void PlanRun::NlpSolve::initVariables() {
  for (int i = 0; i < n_; ++i) {
    z_(nlp_.idxT(i)) = prob_.durations[i];
    lb_(nlp_.idxT(i)) = 0.05;
    ub_(nlp_.idxT(i)) = 1000.0;
  }
  const double yaw0 = run_.req_.start.yaw;
  const JointVector joint_min = run_.robot_.jointMin(), joint_max = run_.robot_.jointMax();
  for (int j = 0; j + 1 < n_; ++j) {
    for (int d = 0; d < 3; ++d) {
      z_(nlp_.idxPos(j, d)) = prob_.waypoints[j](d);
      lb_(nlp_.idxPos(j, d)) = run_.map_.boundsMin()(d);
      ub_(nlp_.idxPos(j, d)) = run_.map_.boundsMax()(d);
    }
    z_(nlp_.idxYaw(j)) = prob_.yaws[j];
    lb_(nlp_.idxYaw(j)) = yaw0 - 2 * M_PI;
    ub_(nlp_.idxYaw(j)) = yaw0 + 2 * M_PI;
    for (int d = 0; d < nlp_.numJoints(); ++d) {
      z_(nlp_.idxJoint(j, d)) = prob_.joints[j](d);
      lb_(nlp_.idxJoint(j, d)) = joint_min(d);
      ub_(nlp_.idxJoint(j, d)) = joint_max(d);
    }
  }
  const FinalConfigMap& map = end_.map;
  const int np = nlp_.setup().final_map.numParams();
  for (int m = 0; m < np; ++m) {
    z_(nlp_.idxParam(m)) = end_.p0(m);
    lb_(nlp_.idxParam(m)) = std::isfinite(map.p_lower(m)) ? map.p_lower(m) : yaw0 - 2 * M_PI;
    ub_(nlp_.idxParam(m)) = std::isfinite(map.p_upper(m)) ? map.p_upper(m) : yaw0 + 2 * M_PI;
  }
}

bool PlanRun::NlpSolve::solve(NlpSolution* sol, PlanStatus* fail_status, std::string* fail_reason) {
  if (startOutsideCorridor(fail_status, fail_reason)) return false;
  scale_ = scaling();
  initSamples();
  // First screen: hull rows within 0.4 m of a face and 0.2 m of the face's nearest vertex,
  // limit rows above 40 % of the limit with the matching sign. SLSQP's work per iteration
  // grows with rows x variables^2, so the dominated vertex rows are left out; the rounds below
  // add what the solution comes near. (With one NLP over a whole slalom, 0.25 m let round 0
  // end 0.6 m outside the corridor; with windows of four segments 0.4 m halves the work of
  // 0.7 m on the slalom and building families at the same success.)
  screen(0.4, 0.6, 0.2, 0);
  guardSegmentEnds();
  if (!rounds(fail_status, fail_reason)) return false;
  return finish(sol, fail_status, fail_reason);
}

bool PlanRun::NlpSolve::startOutsideCorridor(PlanStatus* fail_status, std::string* fail_reason) {
  // The start state is fixed: if its envelope already leaves the first polyhedron (faces of a
  // decomposition can lie closer than the obstacles), no trajectory in this corridor exists.
  Eigen::VectorXd v0;
  nlp_.sampleRows(z_, {0, 0.0}, &v0, nullptr);
  const int geo = nlp_.rowsPerSample(0) - nlp_.limitRows();
  const double out0 = geo > 0 ? v0.head(geo).maxCoeff() - nlp_.setup().sample_margin : 0.0;
  if (out0 <= 1e-9) return false;
  *fail_status = PlanStatus::kNoCorridor;
  std::ostringstream w;
  w << "the robot " << (run_.cfg_.envelope == Envelope::kSphere ? "sphere" : "hull")
    << " at the start sticks " << out0 << " m out of the corridor's first polyhedron";
  *fail_reason = w.str();
  return true;
}

SlsqpScaling PlanRun::NlpSolve::scaling() {
  // Variable scaling: durations relative to their initial guess (seconds vary by segment);
  // lengths and angles are already of order one.
  SlsqpScaling scale;
  scale.scale = Eigen::VectorXd::Ones(nz_);
  for (int i = 0; i < n_; ++i) scale.scale(nlp_.idxT(i)) = z_(nlp_.idxT(i));
  // The durations enter the jerk cost as T^-5: in log T the quasi-Newton model fits it far
  // better, and the objective relative to its initial value gives SLSQP steps of order one
  // (together they halve the evaluations of a solve; the first step of the plain scaling
  // often jumped to 10x the time and spent dozens of evaluations walking back).
  scale.log_entries = n_;
  scale.objective_scale = std::max(1e-9, std::abs(nlp_.cost(z_, nullptr)));
  return scale;
}

void PlanRun::NlpSolve::initSamples() {
  const int K = 12;
  for (int i = 0; i < n_; ++i)
    for (int k = (i == 0 ? 1 : 0); k <= K; ++k) samples_.push_back({i, static_cast<double>(k) / K});
}

// A hull row (vertex k, face f) is screened in when it is within hull_slack of its face and,
// with a dominance d > 0, within d of the vertex nearest to that face at that sample: a
// vertex that far behind another one cannot become the binding one within a solve (the
// attitude and yaw move little), and the dense check adds it back if it does.
int PlanRun::NlpSolve::screen(double hull_slack, double lim_slack, double dominance, int from_sample) {
  int added = 0;
  Eigen::VectorXd vals;
  if (from_sample == 0) max_row_ = -1e300;
  for (int s = from_sample; s < static_cast<int>(samples_.size()); ++s) {
    nlp_.sampleRows(z_, samples_[s], &vals, nullptr);
    max_row_ = std::max(max_row_, vals.maxCoeff());
    const int geo = nlp_.rowsPerSample(samples_[s].segment) - nlp_.limitRows();
    const int nf = poly_env_ ? geo / nv_ : geo;
    face_max_.assign(static_cast<size_t>(nf), -1e300);
    if (poly_env_ && dominance > 0.0)
      for (int r = 0; r < geo; ++r) face_max_[static_cast<size_t>(r % nf)] = std::max(face_max_[static_cast<size_t>(r % nf)], vals(r));
    for (int r = 0; r < vals.size(); ++r) {
      const RowKind kind = nlp_.rowKind(samples_[s].segment, r);
      double slack = kind == RowKind::kHull ? hull_slack : lim_slack;
      if (kind == RowKind::kJointLimit) slack = 0.3;
      if (kind == RowKind::kHull && poly_env_ && dominance > 0.0 && vals(r) < face_max_[static_cast<size_t>(r % nf)] - dominance)
        continue;
      if (vals(r) > -slack && active_.insert({s, r}).second) ++added;
    }
  }
  return added;
}

// The first screen leaves out every face farther than its slack from the initial guess; a
// round that never sees a face can cross it by far (S1: 0.7 m through the ceiling of the
// middle polyhedron at both its waypoints), and the round after it, from that point with a fresh
// quasi-Newton model, costs as much again (55 evaluations in two rounds; 18 in one with these
// rows). One row per face at each waypoint keeps the waypoints, which move most, on the inner
// side of every face. Inside a segment, the dense check still adds what the solution comes near.
int PlanRun::NlpSolve::guardSegmentEnds() {
  if (!poly_env_) return 0;
  int added = 0;
  Eigen::VectorXd vals;
  for (int s = 0; s < static_cast<int>(samples_.size()); ++s) {
    const double frac = samples_[s].fraction;
    if (frac > 0.0 && frac < 1.0) continue;
    nlp_.sampleRows(z_, samples_[s], &vals, nullptr);
    const int nf = (nlp_.rowsPerSample(samples_[s].segment) - nlp_.limitRows()) / nv_;
    for (int f = 0; f < nf; ++f) {
      int nearest = f;
      bool screened = false;
      for (int k = 0; k < nv_ && !screened; ++k) {
        const int r = k * nf + f;
        screened = active_.count({s, r}) > 0;
        if (vals(r) > vals(nearest)) nearest = r;
      }
      if (!screened && active_.insert({s, nearest}).second) ++added;
    }
  }
  return added;
}

bool PlanRun::NlpSolve::rounds(PlanStatus* fail_status, std::string* fail_reason) {
  for (int round = 0; round < kMaxRounds; ++round) {
    if (run_.remaining() <= 0.0) {
      *fail_status = PlanStatus::kTimeLimit;
      *fail_reason = "time limit of " + std::to_string(run_.cfg_.max_solve_time_s) + " s reached";
      return false;
    }
    const SolveOutcome so = slsqp();
    if (solverStopped(so, fail_status, fail_reason)) return false;
    // Re-choose the rows: add near-active ones at the samples, then refine where the dense
    // check finds the continuous trajectory violating between samples.
    const int added_screen = screen(0.05, 0.1, 0.0, 0);
    dc_ = nlp_.denseCheck(z_, 0.01);
    if (run_.diagnosing())
      run_.diagnose("n=%d round %d: code %d evals %d rows %zu -> +%d rows, dense viol %.3g clr %.3g T %.3f", n_,
                    round, static_cast<int>(so.code), so.evals, active_.size(), added_screen, dc_.max_violation,
                    dc_.min_clearance, z_.head(n_).sum());
    const int added_dense = refineDense();
    const RoundEnd end = roundEnd(round, !(added_screen == 0 && added_dense == 0), fail_status, fail_reason);
    if (end == RoundEnd::kFailed) return false;
    if (end == RoundEnd::kConverged) break;
  }
  return true;
}

SolveOutcome PlanRun::NlpSolve::slsqp() {
  const auto t_nlp = Clock::now();
  const SolveOutcome so =
      runSlsqp(nlp_, samples_, active_, lb_, ub_, scale_, &z_, run_.cfg_.max_iterations, run_.remaining(), ftol_rel_);
  run_.result_.stats.nlp_time_ms += msSince(t_nlp);
  run_.result_.stats.iterations += so.evals;
  return so;
}

bool PlanRun::NlpSolve::solverStopped(const SolveOutcome& so, PlanStatus* fail_status, std::string* fail_reason) const {
  if (!so.error.empty()) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = "solver callback failed: " + so.error;
    return true;
  }
  if (so.code == NLOPT_MAXTIME_REACHED) {
    *fail_status = PlanStatus::kTimeLimit;
    *fail_reason = "time limit of " + std::to_string(run_.cfg_.max_solve_time_s) + " s reached in SLSQP";
    return true;
  }
  if (so.code == NLOPT_MAXEVAL_REACHED) {
    *fail_status = PlanStatus::kIterationLimit;
    *fail_reason = "SLSQP reached its evaluation limit of " + std::to_string(run_.cfg_.max_iterations);
    return true;
  }
  if (so.code < 0 && so.code != NLOPT_ROUNDOFF_LIMITED) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = std::string("SLSQP failed: ") + nloptResultText(so.code);
    // Infeasible linearisations usually mean the corridor is too tight: let the caller
    // retry with more segments.
    return true;
  }
  return false;
}

int PlanRun::NlpSolve::refineDense() {
  if (!(dc_.max_violation > 1e-3 || dc_.min_clearance < run_.cfg_.safety_margin)) return 0;
  const int before = static_cast<int>(samples_.size());
  for (const auto& w : dc_.worst) {
    bool dup = false;
    for (const auto& s : samples_) dup = dup || (s.segment == w.segment && std::abs(s.fraction - w.fraction) < 1e-9);
    if (!dup) samples_.push_back(w);
  }
  const int added = screen(0.05, 0.1, 0.0, before);
  ++run_.result_.stats.refinements;
  return added;
}

PlanRun::NlpSolve::RoundEnd PlanRun::NlpSolve::roundEnd(int round, bool rows_added, PlanStatus* fail_status,
                                                        std::string* fail_reason) {
  const double safety_margin = run_.cfg_.safety_margin;
  // Rows added while strictly satisfied do not change a KKT point, so re-solve only when
  // a sampled row or the dense check is actually violated.
  const bool violated = dc_.max_violation > 1e-3 || dc_.min_clearance < safety_margin || max_row_ > 1e-6;
  if (run_.diagnosing()) diagnoseViolations();
  if (!violated) return RoundEnd::kConverged;
  ftol_rel_ = 1e-7;
  // Only the sampled rows are short, by less than their extra inner margin (sample_margin),
  // while the continuous trajectory itself keeps the required clearance and limits: that
  // is what verify() and the exact audit certify, so let them decide instead of failing
  // (e.g. an EE goal deep in a recess, where SLSQP stalls microns short of the extra margin).
  const bool dense_ok = dc_.max_violation <= 1e-3 && dc_.min_clearance >= safety_margin;
  if (!rows_added && dense_ok) return RoundEnd::kConverged;
  // SLSQP sometimes stops (ftol) on a slightly infeasible point; a restart from there,
  // with a fresh quasi-Newton model, usually repairs it. Give up after two such stalls.
  if (!rows_added && ++stalls_ < 2) return RoundEnd::kAgain;
  if (!rows_added) {
    *fail_status = PlanStatus::kSolverFailure;
    std::ostringstream w;
    w << "SLSQP ended infeasible (max normalised violation " << dc_.max_violation << ", min clearance "
      << dc_.min_clearance << " m)";
    *fail_reason = w.str();
    return RoundEnd::kFailed;
  }
  if (round == kMaxRounds - 1) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = "constraint refinement did not settle in " + std::to_string(kMaxRounds) + " rounds";
    return RoundEnd::kFailed;
  }
  return RoundEnd::kAgain;
}

void PlanRun::NlpSolve::diagnoseViolations() {
  Eigen::VectorXd vals;
  for (size_t s = 0; s < samples_.size(); ++s) {
    nlp_.sampleRows(z_, samples_[s], &vals, nullptr);
    for (int r = 0; r < vals.size(); ++r)
      if (vals(r) > 1e-6)
        run_.diagnose("  violated: sample %zu (seg %d frac %.3f) row %d kind %d value %.4f active %d", s,
                      samples_[s].segment, samples_[s].fraction, r, static_cast<int>(nlp_.rowKind(samples_[s].segment, r)),
                      vals(r), static_cast<int>(active_.count({static_cast<int>(s), r})));
  }
  for (const auto& w : dc_.worst) run_.diagnose("  dense worst: seg %d frac %.4f", w.segment, w.fraction);
}

bool PlanRun::NlpSolve::finish(NlpSolution* sol, PlanStatus* fail_status, std::string* fail_reason) {
  // A look-ahead window's last segments are solved but not kept: only its kept part must verify.
  const std::string bad = run_.verify(nlp_, z_, &dc_, prob_.window_end ? prob_.keep : -1);
  if (!bad.empty()) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = "final verification failed: " + bad;
    return false;
  }
  sol->trajectory = nlp_.trajectory(z_);
  sol->z = z_;
  sol->dense = dc_;
  nlp_.cost(z_, nullptr, &sol->cost_x, &sol->cost_psi, &sol->cost_theta);
  return true;
}

bool PlanRun::solveNlp(const NlpProblem& prob, const EndChoice& end, NlpSolution* sol, PlanStatus* fail_status,
                       std::string* fail_reason) {
  NlpSolve solve(*this, prob, end);
  return solve.solve(sol, fail_status, fail_reason);
}

}  // namespace am_planning::detail
