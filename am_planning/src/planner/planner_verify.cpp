// Planner stage 5: the final audit. The exact audit of a solved trajectory against the true
// geometry (boxes, and occupied voxels unless the boxes are the map's whole geometry;
// trajectory_audit.h) gates every success; a finding is
// repaired by re-solving with a raised safety margin, at most twice.
#include <algorithm>
#include <string>
#include <vector>

#include "planner_internal.h"

namespace am_planning::detail {

std::string PlanRun::auditResult(const CoupledTrajectory& traj, TrajectoryAudit* audit) const {
  AuditGeometry geo;
  geo.boxes = map_.boxes();
  // Exact geometry (issue 19): the boxes are the truth, their voxels only a conservative
  // picture that a plan through an opening at an angle to the grid may cross.
  geo.map = map_.exactGeometry() ? nullptr : &map_;
  *audit = auditTrajectory(robot_, cfg_.limits, req_, traj, geo, 0.01);
  return audit->firstViolation(cfg_.audit);
}

bool PlanRun::auditAndRepair(const std::vector<am_mapping::Polyhedron>& polys, const std::vector<Eigen::Vector3d>& wps,
                             const EndChoice& end, bool restarted, PlanStatus* fs, std::string* fr) {
  // Only an audited trajectory is a success. A finding (the corridor or the sampled rows let
  // the hull come closer to the true geometry than cfg_.audit.separation_m) is repaired by
  // re-solving with the safety margin raised by the shortfall plus a centimetre, at most
  // twice; then it is a failure that names the violation.
  const double base_margin = cfg_.safety_margin;
  bool solved = true;
  for (int repair = 0; solved; ++repair) {
    const auto t_audit = Clock::now();
    const std::string bad = auditResult(result_.trajectory, &result_.stats.audit);
    result_.stats.audit_time_ms += msSince(t_audit);
    result_.stats.audit_violation = bad;
    if (bad.empty()) break;
    solved = false;
    *fs = PlanStatus::kSolverFailure;
    *fr = bad;
    if (repair >= 2 || remaining() <= 0.0) break;
    const TrajectoryAudit& au = result_.stats.audit;
    const double depth =
        std::max(0.0, cfg_.audit.separation_m - std::min(au.min_box_separation_m, au.min_voxel_separation_m));
    cfg_.safety_margin += depth + 0.01;
    ++result_.stats.audit_repairs;
    PlanStatus fs2 = PlanStatus::kSolverFailure;
    std::string fr2;
    solved = solveOnCorridor(polys, wps, end, restarted, &fs2, &fr2);
    if (!solved) *fr = bad + "; re-solve with safety margin " + std::to_string(cfg_.safety_margin) + " m failed: " + fr2;
  }
  cfg_.safety_margin = base_margin;
  return solved;
}

}  // namespace am_planning::detail
