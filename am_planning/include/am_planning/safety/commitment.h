// Commitment to observed free space (issue 18): of a plan made with unknown space treated as
// free, the part the robot may fly. The committed trajectory is the plan up to a commit time
// followed by a stopping tail that brings the multirotor and the arm to rest within every
// limit; its whole swept hull lies in space the map has observed free. The rest of the plan
// is optimistic: shown, never flown. ROS-free; Eigen + the am_mapping core.
#pragma once

#include <string>

#include "am_mapping/voxel_grid.h"
#include "am_planning/model/plan_request.h"
#include "am_planning/safety/map_guard.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

struct CommitConfig {
  double dt_s{0.02};      ///< s, spacing of the swept-hull samples
  double margin_m{0.03};  ///< m, every blocked cell grown by this per side (>= v_max dt_s / 2)
  double step_s{0.1};     ///< s, spacing of the commit times tried back from the first contact
  /// s; a plan whose start hull is nearer than margin_m to a cell not known free (the robot took
  /// off or stopped there: the true geometry clears that hull) may take this long to get the
  /// margin back, each sample till then keeping the start's own clearance (in whole quarters of
  /// the margin, at least two) less a quarter; 0: such a start commits nothing, the robot stays.
  double escape_s{0.0};
  /// Empty when valid, else the reason naming the field.
  std::string validate() const;
};

struct Commitment {
  /// False when no committed trajectory exists: even the stopping tail from the plan's start
  /// meets space that is not known free (the robot must keep what it flies now).
  bool ok{false};
  /// True when the whole plan is clear: the committed trajectory is the plan (to its goal).
  bool whole_plan{false};
  double t_commit{0.0};       ///< s, plan time where the committed part of the plan ends
  double tail_s{0.0};         ///< s, duration of the stopping tail (0 for the whole plan)
  double t_first_contact{-1.0};  ///< s, first plan time whose hull meets a blocked cell (-1: none)
  Eigen::Vector3d contact_cell{Eigen::Vector3d::Zero()};  ///< m, centre of that cell
  CoupledTrajectory trajectory;  ///< plan on [0, t_commit], then the tail; ends at rest (valid when ok)
  int tails_tried{0};            ///< stopping tails checked
  std::string reason;            ///< what was committed, or why nothing
};

/// The committed trajectory of `plan` against `blocked` (cells not known free; cells outside
/// the grid count as blocked, not grown by the margin): the latest commit time t_c (the first contact, then back in
/// step_s steps to 0) such that the plan's hull on [0, t_c] and the hull of the stopping tail
/// (brakingTrajectory from the plan's state at t_c, within `limits`) meet no blocked cell
/// grown by margin_m (exact hull-vs-box tests every dt_s).
Commitment commitToKnownFree(const RobotConfig& robot, const CoupledTrajectory& plan,
                             const am_mapping::VoxelGrid& blocked, const DynamicLimits& limits,
                             const CommitConfig& config);

/// The whole of `plan` when its swept hull meets no blocked cell grown by margin_m (the first
/// check of commitToKnownFree), else nothing (ok false; t_first_contact and contact_cell set),
/// no stopping tail tried: for trajectories that end at rest and are flown whole or not at all
/// (turns and moves to look).
Commitment commitWhole(const RobotConfig& robot, const CoupledTrajectory& plan, const am_mapping::VoxelGrid& blocked,
                       const CommitConfig& config);

/// The first contact of the swept hull of `traj` on [t_from, t_to] with a blocked cell of
/// `grid` grown by `margin` m, or with a cell outside the grid (the map bounds: not grown);
/// see firstContact().
MapCollision firstBlockedContact(const RobotConfig& robot, const CoupledTrajectory& traj, double t_from, double t_to,
                                 const am_mapping::VoxelGrid& grid, double dt, double margin);

}  // namespace am_planning
