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
  if (!(escape_s >= 0.0 && escape_s <= 10.0)) why << "commit escape_s must be in [0, 10] s (got " << escape_s << "); ";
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

namespace {

/// The whole of `plan` from `t_from` when its hull keeps the margin there (ok, whole_plan),
/// else the first contact after t_from (not ok).
Commitment wholeFrom(const RobotConfig& robot, const CoupledTrajectory& plan, const am_mapping::VoxelGrid& blocked,
                     const CommitConfig& config, double t_from) {
  Commitment out;
  if (plan.empty()) {
    out.reason = "empty plan";
    return out;
  }
  const double T = plan.duration();
  const MapCollision first = firstBlockedContact(robot, plan, t_from, T, blocked, config.dt_s, config.margin_m);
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

/// s, the escape of a plan whose start hull is nearer than margin_m to a cell not known free
/// (a robot that took off or stopped beside an obstacle: it is there, so the true geometry
/// clears that hull): the first sample time from which the hull keeps the margin, each sample
/// before it keeping *kept: the start's clearance in whole quarters of the margin, less one
/// (the body tilts as it accelerates away, and the start may be just at a quarter), at least
/// one. 0 when the start keeps the margin; < 0 when no escape within escape_s (or the start
/// keeps less than two quarters).
double escapeTime(const RobotConfig& robot, const CoupledTrajectory& plan, const am_mapping::VoxelGrid& blocked,
                  const CommitConfig& config, double* kept) {
  auto clear = [&](double t, double margin) {
    return !firstBlockedContact(robot, plan, t, t, blocked, config.dt_s, margin).collides;
  };
  if (clear(0.0, config.margin_m)) return 0.0;
  *kept = -1.0;
  // Not below a quarter of the margin: the margin also covers the motion between samples.
  for (int quarter = 3; quarter >= 2 && *kept < 0.0; --quarter)
    if (clear(0.0, 0.25 * quarter * config.margin_m)) *kept = 0.25 * (quarter - 1) * config.margin_m;
  if (*kept < 0.0 || config.escape_s <= 0.0) return -1.0;
  const double t_end = std::min(config.escape_s, plan.duration());
  for (double t = config.dt_s; t <= t_end + 1e-9; t += config.dt_s) {
    if (!clear(t, *kept)) return -1.0;
    if (clear(t, config.margin_m)) return t;
  }
  return -1.0;
}

}  // namespace

Commitment commitWhole(const RobotConfig& robot, const CoupledTrajectory& plan, const am_mapping::VoxelGrid& blocked,
                       const CommitConfig& config) {
  return wholeFrom(robot, plan, blocked, config, 0.0);
}

Commitment commitToKnownFree(const RobotConfig& robot, const CoupledTrajectory& plan,
                             const am_mapping::VoxelGrid& blocked, const DynamicLimits& limits,
                             const CommitConfig& config) {
  double kept = 0.0;
  const double t_escape = plan.empty() ? 0.0 : std::max(0.0, escapeTime(robot, plan, blocked, config, &kept));
  Commitment out = wholeFrom(robot, plan, blocked, config, t_escape);
  std::ostringstream escape;
  if (t_escape > 0.0)
    escape << " (its first " << t_escape << " s leave a start " << kept << " m from a cell not known free)";
  out.reason += escape.str();
  if (out.whole_plan || plan.empty()) return out;
  const double T = plan.duration();
  const MapCollision first{true, out.t_first_contact, out.contact_cell};
  // The hull at first.t - dt was clear; commit times from there back to the start (or to the
  // end of the escape: a stop before it would be checked with the full margin near the start).
  const double latest = std::max(t_escape, first.t - config.dt_s);
  MapCollision stop_hit;
  for (double t_c = latest;; t_c = std::max(t_escape, t_c - config.step_s)) {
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
        << first.t << " s" << escape.str();
      out.reason = r.str();
      return out;
    }
    if (t_c <= t_escape) break;
  }
  std::ostringstream r;
  r << "even stopping at once meets space not known free (" << out.tails_tried << " stops tried; the plan meets cell ["
    << first.voxel.transpose() << "] at " << first.t << " s, the stop at once cell [" << stop_hit.voxel.transpose()
    << "] at " << stop_hit.t << " s of it)";
  out.reason = r.str();
  return out;
}

}  // namespace am_planning
