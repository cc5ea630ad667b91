// Planner stage 4: the NLP solve on one corridor. The initial guess (waypoints, yaw/joints by
// path length, times from the limits, the cost's optimum and a trapezoidal profile), the start
// check against the first polyhedron, row screening, SLSQP rounds with re-screening and dense
// refinement, the final verification (verify), and the restart with the end pose pinned. Long
// corridors are solved in windows (solveWindowed; PlannerConfig::window_segments), each window
// the same coupled NLP (solveNlp) over a few segments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <vector>

#include "planner_internal.h"
#include "planner_slsqp.h"
#include "planner_time_allocation.h"
#include "planner_window.h"

namespace am_planning::detail {

namespace {

/// Rest-to-rest time of a trapezoidal (bang-coast-bang) profile over distance d.
double trapezoidTime(double d, double v, double a) {
  d = std::abs(d);
  if (d <= v * v / a) return 2.0 * std::sqrt(d / a);
  return d / v + v / a;
}

}  // namespace

bool PlanRun::solveWithRestart(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                               const EndChoice& end, PlanStatus* fs, std::string* fr, bool* restarted) {
  bool solved = solveOnCorridor(polys, wps, end, false, fs, fr);
  *restarted = false;
  if (!solved && *fs == PlanStatus::kSolverFailure && remaining() > 0.0) {
    // Same segments, different start: end configuration pinned, slower time allocation.
    PlanStatus fs2 = PlanStatus::kSolverFailure;
    std::string fr2;
    solved = solveOnCorridor(polys, wps, end, true, &fs2, &fr2);
    *restarted = true;
    if (!solved && fs2 != PlanStatus::kSolverFailure) {
      *fs = fs2;
      *fr = fr2;
    }
  }
  return solved;
}

InitialGuess PlanRun::initialGuess(const std::vector<Eigen::Vector3d>& wps, const EndChoice& end, bool restart) const {
  const int n = static_cast<int>(wps.size()) + 1;
  // Waypoints given, yaw/joints interpolated by path length, times from the limits.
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
  InitialGuess g;
  g.T_total = (restart ? 1.5 : 1.0) * std::max({T_pos, T_path, T_yaw, T_joint, T_cost, 1.0});
  for (int i = 0; i < n; ++i) {
    const double share = use_prof ? prof[i] / prof_sum : (cum[i + 1] - cum[i]) / L;
    g.durations.push_back(std::max(g.T_total * share, 0.2 * g.T_total / n));
  }
  for (int j = 0; j + 1 < n; ++j) {
    const double f = cum[j + 1] / L;
    g.waypoints.push_back(pts[j + 1]);
    g.yaws.push_back(req_.start.yaw + f * (end.yaw - req_.start.yaw));
    g.joints.push_back(req_.start.joints + f * (end.theta - req_.start.joints));
  }
  if (diagnosing())
    diagnose("initial T %.3f (pos %.2f path %.2f yaw %.2f joint %.2f cost %.2f)", g.T_total, T_pos,
                 T_path, T_yaw, T_joint, T_cost);
  return g;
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
  const InitialGuess guess = initialGuess(wps, end, restart);
  // A look-ahead may end at interior waypoint j only where the robot can rest in polyhedron j.
  std::vector<StartState> rests(static_cast<size_t>(std::max(0, n - 1)));
  std::vector<char> rest_known(rests.size(), 0), rest_fits(rests.size(), 0);
  const RestTest rest_ok = [&](int j) {
    if (!rest_known[j]) {
      rest_known[j] = 1;
      rest_fits[j] = restPose(polys[j], guess, j, &rests[j]);
    }
    return rest_fits[j] != 0;
  };
  const std::vector<SolveWindow> windows = solveWindows(n, cfg_.window_segments, cfg_.window_commit, rest_ok);
  result_.stats.windows = 0;
  result_.stats.window_refit = false;
  if (windows.size() > 1) return solveWindowed(polys, guess, end, windows, rests, fail_status, fail_reason);
  NlpProblem prob{polys, guess.durations, guess.waypoints, guess.yaws, guess.joints, req_.start, std::nullopt, n};
  NlpSolution sol;
  if (!solveNlp(prob, end, &sol, fail_status, fail_reason)) return false;
  result_.trajectory = sol.trajectory;
  result_.stats.segments = n;
  result_.stats.cost_x = sol.cost_x;
  result_.stats.cost_psi = sol.cost_psi;
  result_.stats.cost_theta = sol.cost_theta;
  result_.stats.arrival_time_s = result_.trajectory.duration();
  result_.stats.path_length_m = sol.dense.path_length;
  result_.stats.min_clearance_m = sol.dense.min_clearance;
  result_.stats.max_violation = std::max(0.0, sol.dense.max_violation);
  return true;
}

bool PlanRun::restPose(const am_mapping::Polyhedron& poly, const InitialGuess& guess, int j, StartState* rest) const {
  // Level (at rest) envelope inside the polyhedron with the NLP's margins and 2 cm to spare.
  const double margin = cfg_.safety_margin + NlpSetup().sample_margin + 0.02;
  const bool sphere = cfg_.envelope == Envelope::kSphere;
  const std::vector<Eigen::Vector3d> hull = robotHullVerticesBody(robot_, guess.joints[j]);
  const auto fits = [&](const Eigen::Vector3d& p, double yaw) {
    if (sphere) return ((poly.A * p - poly.b).array() <= -(cfg_.sphere_radius + margin)).all();
    const Eigen::Matrix3d R = rotZ(yaw);
    for (const Eigen::Vector3d& v : hull)
      if (((poly.A * (p + R * v) - poly.b).array() > -margin).any()) return false;
    return true;
  };
  // The guess pose first, then positions towards the polyhedron's seed (on the path, usually
  // central) and turned yaws; the look-ahead is not kept, so only feasibility matters here.
  const Eigen::Vector3d& wp = guess.waypoints[j];
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0})
    for (double dyaw : {0.0, M_PI / 2, -M_PI / 2, M_PI}) {
      const Eigen::Vector3d p = wp + s * (poly.seed - wp);
      if (!fits(p, guess.yaws[j] + dyaw)) continue;
      *rest = StartState();
      rest->position = p;
      rest->yaw = guess.yaws[j] + dyaw;
      rest->joints = guess.joints[j];
      return true;
    }
  return false;
}

bool PlanRun::solveWindowed(const std::vector<am_mapping::Polyhedron>& polys, const InitialGuess& guess, const EndChoice& end,
                            const std::vector<SolveWindow>& windows, const std::vector<StartState>& rests,
                            PlanStatus* fail_status, std::string* fail_reason) {
  const int n = static_cast<int>(polys.size());
  StartState head = req_.start;
  CoupledTrajectory assembled;
  double min_clearance = 1e9, max_violation = 0.0;
  Eigen::VectorXd end_params;
  // The guess, where a window's look-ahead has solved a segment the next window starts with
  // replaced by that solution (it starts from the state the look-ahead continues).
  InitialGuess warm = guess;
  for (size_t k = 0; k < windows.size(); ++k) {
    const SolveWindow& w = windows[k];
    NlpProblem prob;
    prob.polys.assign(polys.begin() + w.first, polys.begin() + w.first + w.count);
    prob.durations.assign(warm.durations.begin() + w.first, warm.durations.begin() + w.first + w.count);
    // Interior waypoint j joins segments j and j + 1.
    for (int j = w.first; j + 1 < w.first + w.count; ++j) {
      prob.waypoints.push_back(warm.waypoints[j]);
      prob.yaws.push_back(warm.yaws[j]);
      prob.joints.push_back(warm.joints[j]);
    }
    prob.head = head;
    if (!w.last) {
      // The look-ahead ends at rest near the waypoint after the window (restPose): a state
      // that can always be reached by braking, so every window stays feasible whatever follows.
      prob.window_end = rests[w.first + w.count - 1];
      prob.keep = w.keep;
    }
    NlpSolution sol;
    if (!solveNlp(prob, end, &sol, fail_status, fail_reason)) {
      std::ostringstream w_why;
      w_why << "window " << k + 1 << " of " << windows.size() << " (segments " << w.first + 1 << ".." << w.first + w.count
            << " of " << n << "): " << *fail_reason;
      *fail_reason = w_why.str();
      return false;
    }
    appendSegments(sol.trajectory, w.keep, &assembled);
    min_clearance = std::min(min_clearance, sol.dense.min_clearance);
    max_violation = std::max(max_violation, sol.dense.max_violation);
    if (w.last) {
      end_params = sol.z.tail(end.map.numParams());
    } else {
      double t_keep = 0.0;
      for (int i = 0; i < w.keep; ++i) t_keep += sol.trajectory.position.segments()[i].duration;
      head = startStateFrom(sol.trajectory.sample(robot_, t_keep));
      // Not the look-ahead's last segment: it brakes to the rest end, which the next window
      // does not (that end is no waypoint of it).
      for (int i = w.keep; i + 1 < w.count; ++i) {
        const SegmentEnd e = segmentEnd(sol.trajectory, i);
        warm.durations[w.first + i] = sol.trajectory.position.segments()[i].duration;
        warm.waypoints[w.first + i] = e.position;
        warm.yaws[w.first + i] = e.yaw;
        warm.joints[w.first + i] = e.joints;
      }
    }
  }
  result_.stats.windows = static_cast<int>(windows.size());
  result_.stats.segments = n;

  // The one MINCO spline of the whole corridor through the same waypoints and durations (C^4
  // everywhere, the windows' joins smoothed): kept when it passes the same verification.
  {
    NlpSetup setup;
    setup.robot = robot_;
    setup.config = cfg_;
    setup.start = req_.start;
    setup.goal = req_.goal;
    setup.final_map = end.map;
    setup.polyhedra = polys;
    CoupledNlp full(setup);
    Eigen::VectorXd z(full.numVariables());
    for (int i = 0; i < n; ++i) z(full.idxT(i)) = assembled.position.segments()[i].duration;
    for (int j = 0; j + 1 < n; ++j) {
      const SegmentEnd e = segmentEnd(assembled, j);
      for (int d = 0; d < 3; ++d) z(full.idxPos(j, d)) = e.position(d);
      z(full.idxYaw(j)) = e.yaw;
      for (int d = 0; d < 2; ++d) z(full.idxJoint(j, d)) = e.joints(d);
    }
    for (int m = 0; m < end_params.size(); ++m) z(full.idxParam(m)) = end_params(m);
    DenseCheck dc;
    if (verify(full, z, &dc).empty()) {
      result_.trajectory = full.trajectory(z);
      full.cost(z, nullptr, &result_.stats.cost_x, &result_.stats.cost_psi, &result_.stats.cost_theta);
      result_.stats.window_refit = true;
      result_.stats.arrival_time_s = result_.trajectory.duration();
      result_.stats.path_length_m = dc.path_length;
      result_.stats.min_clearance_m = dc.min_clearance;
      result_.stats.max_violation = std::max(0.0, dc.max_violation);
      return true;
    }
  }
  result_.trajectory = assembled;
  const TrajectoryCosts c = trajectoryCosts(assembled);
  result_.stats.cost_x = c.x;
  result_.stats.cost_psi = c.psi;
  result_.stats.cost_theta = c.theta;
  result_.stats.arrival_time_s = assembled.duration();
  double length = 0.0;
  Eigen::Vector3d prev = req_.start.position;
  for (double t = 0.01; t < assembled.duration() + 0.01; t += 0.01) {
    const Eigen::Vector3d x = assembled.position.evaluate(std::min(t, assembled.duration()));
    length += (x - prev).norm();
    prev = x;
  }
  result_.stats.path_length_m = length;
  // Each window's own figures (look-ahead included, so conservative).
  result_.stats.min_clearance_m = min_clearance;
  result_.stats.max_violation = std::max(0.0, max_violation);
  return true;
}

bool PlanRun::solveNlp(const NlpProblem& prob, const EndChoice& end, NlpSolution* sol, PlanStatus* fail_status,
                       std::string* fail_reason) {
  const int n = static_cast<int>(prob.polys.size());
  NlpSetup setup;
  setup.robot = robot_;
  setup.config = cfg_;
  setup.start = prob.head;
  setup.goal = req_.goal;
  if (!prob.window_end) setup.final_map = end.map;
  setup.window_end = prob.window_end;
  setup.polyhedra = prob.polys;
  CoupledNlp nlp(setup);
  const int nz = nlp.numVariables();
  Eigen::VectorXd z(nz), lb(nz), ub(nz);
  for (int i = 0; i < n; ++i) {
    z(nlp.idxT(i)) = prob.durations[i];
    lb(nlp.idxT(i)) = 0.05;
    ub(nlp.idxT(i)) = 1000.0;
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int d = 0; d < 3; ++d) {
      z(nlp.idxPos(j, d)) = prob.waypoints[j](d);
      lb(nlp.idxPos(j, d)) = map_.boundsMin()(d);
      ub(nlp.idxPos(j, d)) = map_.boundsMax()(d);
    }
    z(nlp.idxYaw(j)) = prob.yaws[j];
    lb(nlp.idxYaw(j)) = req_.start.yaw - 2 * M_PI;
    ub(nlp.idxYaw(j)) = req_.start.yaw + 2 * M_PI;
    for (int d = 0; d < 2; ++d) {
      z(nlp.idxJoint(j, d)) = prob.joints[j](d);
      lb(nlp.idxJoint(j, d)) = robot_.joint_min(d);
      ub(nlp.idxJoint(j, d)) = robot_.joint_max(d);
    }
  }
  const int np = nlp.setup().final_map.numParams();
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
  SlsqpScaling scale;
  scale.scale = Eigen::VectorXd::Ones(nz);
  for (int i = 0; i < n; ++i) scale.scale(nlp.idxT(i)) = z(nlp.idxT(i));
  // The durations enter the jerk cost as T^-5: in log T the quasi-Newton model fits it far
  // better, and the objective relative to its initial value gives SLSQP steps of order one
  // (together they halve the evaluations of a solve; the first step of the plain scaling
  // often jumped to 10x the time and spent dozens of evaluations walking back).
  scale.log_entries = n;
  scale.objective_scale = std::max(1e-9, std::abs(nlp.cost(z, nullptr)));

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
  // First screen: hull rows within 0.4 m of a face and 0.2 m of the face's nearest vertex,
  // limit rows above 40 % of the limit with the matching sign. SLSQP's work per iteration
  // grows with rows x variables^2, so the dominated vertex rows are left out; the rounds below
  // add what the solution comes near. (With one NLP over a whole slalom, 0.25 m let round 0
  // end 0.6 m outside the corridor; with windows of four segments 0.4 m halves the work of
  // 0.7 m on the slalom and building families at the same success.)
  screen(0.4, 0.6, 0.2, 0);

  DenseCheck dc;
  const int max_rounds = 8;
  // NLopt 2.6.1's SLSQP also stops on the cost tolerance at an infeasible iterate; after a
  // round that ended infeasible, the next one runs with a much tighter tolerance so that it
  // keeps going until the constraints are met.
  double ftol_rel = 1e-4;
  int stalls = 0;
  for (int round = 0; round < max_rounds; ++round) {
    if (remaining() <= 0.0) {
      *fail_status = PlanStatus::kTimeLimit;
      *fail_reason = "time limit of " + std::to_string(cfg_.max_solve_time_s) + " s reached";
      return false;
    }
    const auto t_nlp = Clock::now();
    const SolveOutcome so = runSlsqp(nlp, samples, active, lb, ub, scale, &z, cfg_.max_iterations, remaining(), ftol_rel);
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
    if (diagnosing())
      diagnose("n=%d round %d: code %d evals %d rows %zu -> +%d rows, dense viol %.3g clr %.3g T %.3f", n,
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
    if (diagnosing()) {
      Eigen::VectorXd vals;
      for (size_t s = 0; s < samples.size(); ++s) {
        nlp.sampleRows(z, samples[s], &vals, nullptr);
        for (int r = 0; r < vals.size(); ++r)
          if (vals(r) > 1e-6)
            diagnose("  violated: sample %zu (seg %d frac %.3f) row %d kind %d value %.4f active %d", s,
                         samples[s].segment, samples[s].fraction, r, static_cast<int>(nlp.rowKind(samples[s].segment, r)),
                         vals(r), static_cast<int>(active.count({static_cast<int>(s), r})));
      }
      for (const auto& w : dc.worst) diagnose("  dense worst: seg %d frac %.4f", w.segment, w.fraction);
    }
    if (!violated) break;
    ftol_rel = 1e-7;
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
  // A look-ahead window's last segments are solved but not kept: only its kept part must verify.
  const std::string bad = verify(nlp, z, &dc, prob.window_end ? prob.keep : -1);
  if (!bad.empty()) {
    *fail_status = PlanStatus::kSolverFailure;
    *fail_reason = "final verification failed: " + bad;
    return false;
  }
  sol->trajectory = nlp.trajectory(z);
  sol->z = z;
  sol->dense = dc;
  nlp.cost(z, nullptr, &sol->cost_x, &sol->cost_psi, &sol->cost_theta);
  return true;
}

std::string PlanRun::verify(CoupledNlp& nlp, const Eigen::VectorXd& z, DenseCheck* dc, int segments) const {
  // Limits within 0.5 % (the requirement is 1 %), clearance >= safety margin (- 0.1 mm), at 1 ms.
  *dc = nlp.denseCheck(z, 1e-3, segments);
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
  // A look-ahead window ends where it was told to (exactly, by construction), not at the goal.
  if (nlp.setup().window_end) return "";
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

}  // namespace am_planning::detail
