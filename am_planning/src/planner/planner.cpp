// The coupled planner: CoupledPlanner::plan() runs the stages in order (PlanRun::run()):
// 1 request checks (planner_checks.cpp) -> 2 end configuration, closed-form arm IK + map check
// (planner_end_config.cpp) -> 3 corridor (planner_corridor.cpp) -> 4 reduced NLP (CoupledNlp)
// solved by NLopt SLSQP over screened, re-chosen sampled rows, with dense check and refinement
// (planner_solve.cpp, planner_slsqp.cpp) -> 5 exact audit (planner_verify.cpp); a failed solve
// is retried with more segments.
#include "am_planning/planner/planner.h"

#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "planner_internal.h"

namespace am_planning {

CoupledPlanner::CoupledPlanner(const RobotConfig& robot, const PlannerConfig& config)
    : robot_(robot), config_(config), corridor_builders_(std::make_shared<const CorridorBuilderSet>(config.corridor)) {}

namespace detail {

PlanResult PlanRun::run() {
  std::string why;
  const PlanStatus input = checkInputs(&why);  // stage 1
  if (input != PlanStatus::kSuccess) return fail(input, why);
  const EndChoice end = chooseEnd();  // stage 2
  if (end.status != PlanStatus::kSuccess) return fail(end.status, end.reason);
  const PlanStatus corridor = buildCorridor(end, &why);  // stage 3
  if (corridor != PlanStatus::kSuccess) return fail(corridor, why);
  std::vector<am_mapping::Polyhedron> polys = result_.corridor.polyhedra;
  if (polys.empty()) return fail(PlanStatus::kNoCorridor, "corridor builder returned no polyhedra");
  std::vector<Eigen::Vector3d> wps = wayPoints(polys);
  PlanStatus fs = PlanStatus::kSolverFailure;
  std::string fr;
  for (int extra = 0; extra <= cfg_.max_extra_segments; ++extra) {
    bool restarted = false;
    bool solved = solveWithRestart(polys, wps, end, &fs, &fr, &restarted);  // stage 4
    if (solved) solved = auditAndRepair(polys, wps, end, restarted, &fs, &fr);  // stage 5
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
    splitLongestSegment(&polys, &wps, end);
  }
  if (fs == PlanStatus::kSolverFailure && cfg_.max_extra_segments > 0)
    fr += " (also with up to " + std::to_string(cfg_.max_extra_segments) + " extra segments)";
  return fail(fs, fr);
}

void PlanRun::diagnose(const char* format, ...) const {
  if (diagnostics_ == nullptr) return;
  char line[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof(line), format, args);
  va_end(args);
  (*diagnostics_)(line);
}

void PlanRun::splitLongestSegment(std::vector<am_mapping::Polyhedron>* polys, std::vector<Eigen::Vector3d>* wps,
                                  const EndChoice& end) const {
  // Paper's remedy for infeasibility: more segments. Split the longest piece of the
  // waypoint polyline in two (both halves keep its polyhedron).
  std::vector<Eigen::Vector3d> pts;
  pts.push_back(req_.start.position);
  pts.insert(pts.end(), wps->begin(), wps->end());
  pts.push_back(end.body_goal);
  size_t longest = 0;
  for (size_t k = 1; k + 1 < pts.size() + 0; ++k)
    if ((pts[k + 1] - pts[k]).norm() > (pts[longest + 1] - pts[longest]).norm()) longest = k;
  polys->insert(polys->begin() + static_cast<long>(longest), (*polys)[longest]);
  wps->insert(wps->begin() + static_cast<long>(longest), 0.5 * (pts[longest] + pts[longest + 1]));
}

}  // namespace detail

PlanResult CoupledPlanner::plan(const PlanRequest& request, const am_mapping::OccupancyMap& map) const {
  try {
    return detail::PlanRun(robot_, config_, request, map, corridor_builders_.get(), diagnostics_.get()).run();
  } catch (const std::exception& e) {
    PlanResult r;
    r.status = PlanStatus::kSolverFailure;
    r.reason = std::string("internal error: ") + e.what();
    return r;
  }
}

}  // namespace am_planning
