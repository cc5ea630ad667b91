// Planner stage 4: the NLP solve on one corridor. The initial guess (waypoints, yaw/joints by
// path length, times from the limits, the cost's optimum and a trapezoidal profile), the final
// verification (verify), and the restart with the end pose pinned; the coupled NLP itself
// (solveNlp: row screening, SLSQP rounds with re-screening and dense refinement) is in
// planner_nlp_solve.cpp. Long corridors are solved in windows (solveWindowed;
// PlannerConfig::window_segments), each window the same coupled NLP over a few segments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "planner_internal.h"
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

/// The NLP of window w: its segments of the (warm-started) guess, from `head`; a look-ahead
/// window ends at rest near the waypoint after it (rests).
NlpProblem windowProblem(const std::vector<am_mapping::Polyhedron>& polys, const InitialGuess& warm, const SolveWindow& w,
                         const StartState& head, const std::vector<StartState>& rests) {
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
  return prob;
}

/// The state at the end of the first `keep` segments of `traj`: where the next window starts.
StartState keptEnd(const RobotConfig& robot, const CoupledTrajectory& traj, int keep) {
  double t_keep = 0.0;
  for (int i = 0; i < keep; ++i) t_keep += traj.position.segments()[i].duration;
  return startStateFrom(traj.sample(robot, t_keep));
}

/// Replaces the guess of the segments window w's look-ahead solved (`traj`) that the next
/// window starts with by that solution.
void warmFromLookAhead(const CoupledTrajectory& traj, const SolveWindow& w, InitialGuess* warm) {
  // Not the look-ahead's last segment: it brakes to the rest end, which the next window
  // does not (that end is no waypoint of it).
  for (int i = w.keep; i + 1 < w.count; ++i) {
    const SegmentEnd e = segmentEnd(traj, i);
    warm->durations[w.first + i] = traj.position.segments()[i].duration;
    warm->waypoints[w.first + i] = e.position;
    warm->yaws[w.first + i] = e.yaw;
    warm->joints[w.first + i] = e.joints;
  }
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
  for (int d = 0; d < end.theta.size(); ++d) T_joint = std::max(T_joint, 1.6 * std::abs(end.theta(d) - req_.start.joints(d)) / lim.joint_rate_max(d));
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
    end.map.J.resize(end.map.offset.size(), 0);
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
      rest->joint_rates = JointVector::Zero(rest->joints.size());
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
    const NlpProblem prob = windowProblem(polys, warm, w, head, rests);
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
      head = keptEnd(robot_, sol.trajectory, w.keep);
      warmFromLookAhead(sol.trajectory, w, &warm);
    }
  }
  result_.stats.windows = static_cast<int>(windows.size());
  result_.stats.segments = n;
  if (refitWindows(polys, end, assembled, end_params)) return true;
  keepAssembled(assembled, min_clearance, max_violation);
  return true;
}

NlpSetup PlanRun::nlpSetup(const StartState& start, const std::vector<am_mapping::Polyhedron>& polys) const {
  NlpSetup setup;
  setup.robot = robot_;
  setup.config = cfg_;
  setup.start = start;
  setup.goal = req_.goal;
  setup.polyhedra = polys;
  return setup;
}

bool PlanRun::refitWindows(const std::vector<am_mapping::Polyhedron>& polys, const EndChoice& end,
                           const CoupledTrajectory& assembled, const Eigen::VectorXd& end_params) {
  const int n = static_cast<int>(polys.size());
  NlpSetup setup = nlpSetup(req_.start, polys);
  setup.final_map = end.map;
  CoupledNlp full(setup);
  Eigen::VectorXd z(full.numVariables());
  for (int i = 0; i < n; ++i) z(full.idxT(i)) = assembled.position.segments()[i].duration;
  for (int j = 0; j + 1 < n; ++j) {
    const SegmentEnd e = segmentEnd(assembled, j);
    for (int d = 0; d < 3; ++d) z(full.idxPos(j, d)) = e.position(d);
    z(full.idxYaw(j)) = e.yaw;
    for (int d = 0; d < full.numJoints(); ++d) z(full.idxJoint(j, d)) = e.joints(d);
  }
  for (int m = 0; m < end_params.size(); ++m) z(full.idxParam(m)) = end_params(m);
  DenseCheck dc;
  if (!verify(full, z, &dc).empty()) return false;
  result_.trajectory = full.trajectory(z);
  full.cost(z, nullptr, &result_.stats.cost_x, &result_.stats.cost_psi, &result_.stats.cost_theta);
  result_.stats.window_refit = true;
  result_.stats.arrival_time_s = result_.trajectory.duration();
  result_.stats.path_length_m = dc.path_length;
  result_.stats.min_clearance_m = dc.min_clearance;
  result_.stats.max_violation = std::max(0.0, dc.max_violation);
  return true;
}

void PlanRun::keepAssembled(const CoupledTrajectory& assembled, double min_clearance, double max_violation) {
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
