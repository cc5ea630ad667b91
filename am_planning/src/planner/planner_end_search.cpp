// Planner stage 2 for an arm without a closed form (any chain but the pitch-pitch arm; issue 22):
// the end configuration from the numeric search of end_config_search.h, tried from several yaw
// hints and two joint references, the start joints (the pose the robot flies with) and the
// middle of the limits (each search gives the configuration nearest its hint and reference),
// until one end pose is free in the map with room around it, then the map of the free end parameters the NLP optimises: none with a fixed
// direction (a direction row in joint space is not affine, so the end is pinned at the searched
// configuration), every joint and the yaw otherwise (a range keeps its terminal rows).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "am_planning/planner/end_config_search.h"
#include "planner_internal.h"

namespace am_planning::detail {

namespace {

/// The affine map of the end parameters around the searched configuration (yaw, q).
void searchedEndMap(const EeGoal& goal, const RobotConfig& robot, double yaw, const JointVector& q, EndChoice* out) {
  const int n = 1 + robot.dof();
  Eigen::VectorXd cfg(n);
  cfg << yaw, q;
  FinalConfigMap& fm = out->map;
  if (goal.mode == DirectionMode::kFixed) {
    fm.offset = cfg;
    fm.J.resize(n, 0);
    fm.p_lower.resize(0);
    fm.p_upper.resize(0);
    out->p0.resize(0);
    return;
  }
  fm.offset = Eigen::VectorXd::Zero(n);
  fm.J = Eigen::MatrixXd::Identity(n, n);
  fm.p_lower.resize(n);
  fm.p_upper.resize(n);
  fm.p_lower << -HUGE_VAL, robot.jointMin();  // an unbounded yaw gets the NLP's +-2 pi around the start
  fm.p_upper << HUGE_VAL, robot.jointMax();
  out->p0 = cfg;
}

}  // namespace

EndChoice PlanRun::searchEnd() const {
  EndChoice out;
  // Yaw hints around the start yaw, nearest first: the search is local to its hint, so another
  // hint gives another configuration when the first one's pose is not free.
  const double kYawHints[] = {0.0, 0.7854, -0.7854, 1.5708, -1.5708, 2.3562, -2.3562, 3.1416};
  constexpr size_t kYaws = sizeof(kYawHints) / sizeof(kYawHints[0]);
  std::vector<std::optional<EndConfigResult>> found;
  std::string search_why, free_why;
  bool any_in_map = false;
  // 8 seeded starts per search (the property test's 24 find 100 %; here the first start, at the
  // reference, usually converges, and the other hints and references cover the rest).
  EndConfigSearchConfig from_start, from_middle;
  from_start.restarts = from_middle.restarts = 8;
  from_start.joint_reference = req_.start.joints;  // in limits: checkInputs refused it otherwise
  for (double clearance : {0.1, 0.02}) {
    for (size_t h = 0; h < 2 * kYaws; ++h) {
      const double yaw_hint = kYawHints[h / 2];
      if (remaining() <= 0.0) {
        out.status = PlanStatus::kTimeLimit;
        out.reason = "time limit of " + std::to_string(cfg_.max_solve_time_s) + " s reached choosing the end pose";
        return out;
      }
      if (found.size() <= h) {
        EndConfigResult r = searchEndConfiguration(robot_.arm, req_.goal, req_.start.yaw + yaw_hint,
                                                   h % 2 == 0 ? from_start : from_middle);
        if (!r.found && search_why.empty()) search_why = r.reason;
        found.push_back(r.found ? std::optional<EndConfigResult>(r) : std::nullopt);
      }
      if (!found[h]) continue;
      const EndConfigResult& r = *found[h];
      const JointVector q = r.joints;
      Eigen::Vector3d body;
      std::string why;
      const bool free = endPoseFree(r.yaw, q, clearance, &body, &why);
      any_in_map = any_in_map || why.find("map bounds") == std::string::npos;
      if (!free) {
        if (free_why.empty()) free_why = why;
        continue;
      }
      out.body_goal = body;
      out.yaw = r.yaw;
      out.theta = q;
      searchedEndMap(req_.goal, robot_, r.yaw, q, &out);
      diagnose("end configuration by search (yaw hint %+.2f rad, joints near the %s, clearance %.2f m): yaw %.3f",
               yaw_hint, h % 2 == 0 ? "start" : "middle of the limits", clearance, r.yaw);
      return out;
    }
  }
  const bool none_found = free_why.empty();
  out.status = none_found || !any_in_map ? PlanStatus::kGoalOutOfWorkspace : PlanStatus::kGoalInCollision;
  out.reason = none_found ? "no arm configuration reaches the end-effector goal " + vecStr(req_.goal.position) +
                                (req_.goal.mode == DirectionMode::kNone ? "" : " with the requested direction") + ": " +
                                search_why
                          : "no collision-free robot pose reaches the end-effector goal " + vecStr(req_.goal.position) +
                                " (the searched end poses: " + free_why + ")";
  return out;
}

}  // namespace am_planning::detail
