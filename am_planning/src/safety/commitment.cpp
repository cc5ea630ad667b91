#include "am_planning/safety/commitment.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace am_planning {

std::string CommitConfig::validate() const {
  std::ostringstream why;
  if (!(dt_s > 0.0 && dt_s <= 0.1)) why << "commit dt_s must be in (0, 0.1] s (got " << dt_s << "); ";
  if (!(margin_m >= 0.0 && margin_m < 1.0)) why << "commit margin_m must be in [0, 1) m (got " << margin_m << "); ";
  if (!(step_s > 0.0 && step_s <= 1.0)) why << "commit step_s must be in (0, 1] s (got " << step_s << "); ";
  return why.str();
}

MapCollision firstBlockedContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                                 const am_mapping::VoxelGrid& grid, double dt, double margin) {
  // The cells beyond the grid are the map bounds (the geofence), not surfaces that a cell seen
  // free may hide part of: the hull may come as near them as the known-map planner lets it.
  return firstGridContact(robot, traj, t_from, t_to, grid, dt, margin);
}

namespace {

/// The stopping tail from the plan's state at t and whether its hull is clear.
MapCollision tailContact(const RobotConfig& robot, const CoupledTrajectory& plan, double t,
                         const am_mapping::VoxelGrid& blocked, const DynamicLimits& limits, const CommitConfig& config,
                         CoupledTrajectory* tail) {
  *tail = brakingTrajectory(plan.sample(robot, t), limits);
  return firstBlockedContact(robot, *tail, 0.0, tail->duration(), blocked, config.dt_s, config.margin_m);
}

}  // namespace

Commitment commitWhole(const RobotConfig& robot, const CoupledTrajectory& plan, const am_mapping::VoxelGrid& blocked,
                       const CommitConfig& config) {
  Commitment out;
  if (plan.empty()) {
    out.reason = "empty plan";
    return out;
  }
  const double T = plan.duration();
  const MapCollision first = firstBlockedContact(robot, plan, 0.0, T, blocked, config.dt_s, config.margin_m);
  if (!first.collides) {
    out.ok = out.whole_plan = true;
    out.t_commit = T;
    out.trajectory = plan;
    out.reason = "the whole plan lies in observed free space";
    return out;
  }
  out.t_first_contact = first.t;
  out.contact_cell = first.voxel;
  out.reason = "the plan meets space not known free at " + std::to_string(first.t) + " s";
  return out;
}

Commitment commitToKnownFree(const RobotConfig& robot, const CoupledTrajectory& plan,
                             const am_mapping::VoxelGrid& blocked, const DynamicLimits& limits,
                             const CommitConfig& config) {
  Commitment out = commitWhole(robot, plan, blocked, config);
  if (out.whole_plan || plan.empty()) return out;
  const double T = plan.duration();
  const MapCollision first{true, out.t_first_contact, out.contact_cell};
  // The hull at first.t - dt was clear; commit times from there back to the start.
  const double latest = std::max(0.0, first.t - config.dt_s);
  MapCollision stop_hit;
  for (double t_c = latest;; t_c = std::max(0.0, t_c - config.step_s)) {
    CoupledTrajectory tail;
    ++out.tails_tried;
    stop_hit = tailContact(robot, plan, t_c, blocked, limits, config, &tail);
    if (!stop_hit.collides) {
      out.ok = true;
      out.t_commit = t_c;
      out.tail_s = tail.duration();
      out.trajectory = t_c > 0.0 ? plan.headThen(t_c, tail) : tail;
      std::ostringstream r;
      r << "committed " << t_c << " s of " << T << " s plus a " << out.tail_s << " s stop; unknown or occupied space at "
        << first.t << " s";
      out.reason = r.str();
      return out;
    }
    if (t_c <= 0.0) break;
  }
  std::ostringstream r;
  r << "even stopping at once meets space not known free (" << out.tails_tried << " stops tried; the plan meets cell ["
    << first.voxel.transpose() << "] at " << first.t << " s, the stop at once cell [" << stop_hit.voxel.transpose()
    << "] at " << stop_hit.t << " s of it)";
  out.reason = r.str();
  return out;
}

}  // namespace am_planning
