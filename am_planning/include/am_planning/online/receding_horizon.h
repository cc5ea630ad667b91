// Receding-horizon flight into partly observed space (issue 18), ROS-free: each replan plans
// to the goal on the map seen so far with unknown space treated as free (the optimistic plan),
// then commits only the part whose swept hull, with a stopping tail to rest, lies in observed
// free space (commitment.h). The robot flies committed trajectories only; a failed replan
// leaves the last one flying, which stops at its end. The goal fails when it is occupied in
// the map seen so far, or when the robot has been stopped too long without committed progress.
// Time is passed in (s, any clock); nothing here reads a clock.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "am_mapping/occupancy_map.h"
#include "am_planning/model/sensor_view.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/commitment.h"

namespace am_planning {

/// A plan that did not help is not tried again at once (the same start, the same obstacle: it
/// would fail again, often at its time cap): not before 0.4 s, doubling to 3.2 s after each one
/// that fails again; one that helps resets it. Times are replan starts (s).
class RetryBackoff {
 public:
  bool ready(double t) const { return t >= retry_at_s_; }
  void failed(double t) {
    backoff_s_ = backoff_s_ > 0.0 ? std::min(2.0 * backoff_s_, kMaxS) : kFirstS;
    retry_at_s_ = t + backoff_s_;
  }
  void helped() { backoff_s_ = 0.0; }
  void reset() { *this = RetryBackoff(); }

 private:
  static constexpr double kFirstS = 0.4, kMaxS = 3.2;
  double retry_at_s_{-1.0};
  double backoff_s_{0.0};
};

struct RecedingHorizonConfig {
  double replan_period_s{0.2};  ///< s, at most this long between replans while a goal flies (>= 5 Hz)
  /// s, a replan starts from the committed reference this far ahead of the moment it begins;
  /// the caller uses max(lead_time_s, leadTime()) so that a slow solve still starts in time.
  double lead_time_s{0.25};
  double stall_timeout_s{8.0};  ///< s, stopped this long with no committed progress: kNoProgress
  double progress_m{0.05};      ///< m, a commit whose stop point moves by more than this is progress
  /// s; no committed stop brought the end-effector progress_m closer to the goal for this long
  /// (the robot moves, but not nearer: it wanders): kNoProgress too
  double approach_timeout_s{40.0};
  int goal_occupied_confirmations{2};  ///< consecutive replans that find the goal occupied before failing
  /// m; the optimistic plan treats unknown space as occupied within this distance of its start
  /// (except within near_keep_goal_m of the goal) and as free beyond, so that the part near the
  /// robot, the part that gets committed, keeps to observed space; a plan that fails so is
  /// retried with unknown space free everywhere. 0: unknown space free everywhere.
  double near_unknown_radius_m{0.0};
  double near_keep_goal_m{1.0};  ///< m, see near_unknown_radius_m
  /// With near_unknown_radius_m: the optimistic plan is made first on the map with every
  /// blocked cell near the start and every occupied cell grown by commit.margin_m (except
  /// within near_keep_goal_m of the goal), the margin the commitment demands, so that a plan
  /// does not graze an obstacle seen where its commitment would be cut; failing that, as above.
  bool plan_keeps_commit_margin{false};
  /// s, wall-clock cap of each planner call of a replan (the planner's own max_solve_time_s is
  /// for plans from rest): a replan that cannot finish in time is better skipped, the robot
  /// flying its committed trajectory meanwhile, than waited for.
  double max_solve_time_s{0.1};
  /// s, the cap instead when the replan starts at rest: a robot that hovers loses nothing by
  /// waiting, and a plan out of a dead end (a full solve, no warm start) often needs more than
  /// max_solve_time_s; with that cap it would never be found and the robot would stall.
  double rest_max_solve_time_s{1.0};
  /// Weight drawing the optimistic plan's yaw to its direction of travel (CostWeights::heading)
  /// so that a forward sensor sees where the robot goes; 0: the yaw is left as the planner
  /// chooses it. The yaw-rate limit holds either way.
  double heading_weight{0.0};
  /// Turning to look: at rest with no commit that moves the robot, because the plan meets
  /// unknown space at a cell the sensor does not see from here, the robot turns in place
  /// (yaw only, rest to rest, within yaw_rate_max, its swept hull known free) to face that cell;
  /// a commit that moves it replaces the turn at once. At most look_turns turns between two
  /// commits that move the robot (0: never turn to look); a turn counts as progress for the
  /// stall clock until it ends, and stops the approach clock while it lasts.
  int look_turns{3};
  double look_min_turn_rad{0.2};  ///< rad, smaller turns are not worth a look
  /// The sensor's view. Unless it sees all round, a replan from rest whose plan first meets
  /// unknown space at a cell out of view (with look_view_margin_rad to spare) turns first to the
  /// nearest yaw that shows the cell (a turn to look, as above) instead of moving where the
  /// sensor cannot see (the move would stop at that cell, unseen); a cell no yaw shows (below a
  /// camera's view) gets no turn.
  SensorView view;
  double look_view_margin_rad{0.17};  ///< rad, see view
  /// m; at rest, when no turn shows the unknown cell the plan first meets (below a camera's
  /// view, say: the arm hangs below the body), the robot moves up to this far (rest to rest, a
  /// straight line, the whole swept hull known free) to a pose from which the sensor sees it,
  /// at most once per cell; it counts as a turn to look (look_turns). 0: never.
  double look_back_max_m{0.0};
  /// m; a commit whose stop leaves the end-effector this near the goal (and its approach
  /// direction within arrive_direction_tol_rad of a fixed direction, or inside a range) ends
  /// the replans as committed to the goal: flying it reaches the goal within the action's
  /// tolerances, though the plan's last centimetres lie beyond observed free space.
  double arrive_tolerance_m{0.02};
  double arrive_direction_tol_rad{0.035};  ///< rad, see arrive_tolerance_m
  /// m; route hysteresis: while the previous optimistic plan still continues from the replan's
  /// start and meets no occupied cell, it is kept over a new plan unless the new one's committed
  /// stop brings the end-effector this much nearer the goal, or the old one no longer moves the
  /// robot. Without it, replans shuttle between two routes around unseen space (each reversal
  /// undoing the last commit). < 0 (the default): every replan takes the new plan (kept routes
  /// shuttle less but stall sooner at the same unseen cells: no gain in am_bench_online, and the
  /// second commitment check raises replan p95 from about 45 to 71 ms).
  double keep_route_m{-1.0};
  /// m; when the optimistic plan's first contact is an occupied cell (the commitment grows every
  /// blocked cell by commit.margin_m, the planner keeps only its own safety margin, so a plan
  /// grazing an obstacle seen is cut short there, from rest at once), the replan plans again
  /// keeping the hull this far from the corridor faces and takes that plan when it commits
  /// further. 0: never. (The second plan only where the first grazes: planning every replan
  /// with the margin fails from starts closer than it to an obstacle or the bounds.)
  double plan_margin_m{0.0};
  CommitConfig commit;
  /// Empty when valid, else the reason naming the field.
  std::string validate() const;
};

/// How a goal stands after a replan or a check.
enum class OnlineOutcome {
  kActive = 0,          ///< flying or waiting on committed parts
  kCommittedToGoal = 1, ///< the committed trajectory is the whole plan to the goal: no more replans
  kGoalOccupied = 2,    ///< the goal is occupied (or no hover pose reaches it) in the map seen so far
  kNoProgress = 3,      ///< stopped for stall_timeout_s with no committed progress
};
const char* toString(OnlineOutcome outcome);

/// One replan: the optimistic plan from `t0` and what of it may be flown.
struct OnlineStep {
  double t0{0.0};            ///< s, the time the plan and its committed trajectory start
  PlanResult plan;           ///< the optimistic plan (unknown = free); trajectory valid when plan.ok()
  Commitment commitment;     ///< of plan.trajectory against the map's blockedGrid()
  uint64_t map_revision{0};  ///< the map revision planned and committed on
  /// False when nothing was planned: a move to look is flown (look_back_max_m), and nothing
  /// replaces it before its end, where the sensor looks.
  bool planned{true};
  /// True when commitment.trajectory should be flown from t0 (replacing the committed one).
  bool commit{false};
  /// commitment.trajectory is a turn in place to look (see look_turns) at commitment.contact_cell
  bool look{false};
  /// ... or a move to a pose from which the sensor sees it (look_back_max_m); look is set too
  bool look_from_elsewhere{false};
  /// plan.trajectory is the rest of the previous route, kept (keep_route_m) over the new plan
  /// (whose status and stats `plan` still holds) or in place of a failed one
  bool kept_route{false};
  OnlineOutcome outcome{OnlineOutcome::kActive};
  std::string reason;  ///< what happened, for logs and results
};

/// The state of one goal flown online. Not thread-safe: one caller thread.
class RecedingHorizon {
 public:
  RecedingHorizon(const RobotConfig& robot, const RecedingHorizonConfig& config);

  /// A new goal, from time `now`; forgets the previous goal's state (not what the robot flies).
  void start(uint32_t goal_id, const EeGoal& goal, double now);
  uint32_t goalId() const { return goal_id_; }
  const EeGoal& goal() const { return goal_; }
  bool active() const { return active_; }
  void finish() { active_ = false; }

  /// Plans from `start` (the state at t0: the committed reference there, or the measured state
  /// at rest) with `planner` on `map` (read-only; the caller holds it unchanged) and commits.
  /// Updates the goal-occupied count; does not change what is flown (see accept()).
  OnlineStep replan(const CoupledPlanner& planner, const StartState& start, double t0,
                    const am_mapping::OccupancyMap& map);
  /// The latency (s) the caller measured for the last replan (waiting for the map included):
  /// leadTime() plans for the larger of it and the solve time.
  void recordLatency(double seconds);
  /// The caller flies step.commitment.trajectory from step.t0 (it was sent in time).
  void accept(const OnlineStep& step);
  /// Stall check at `now`: kNoProgress once the robot has rested at the end of its committed
  /// trajectory for stall_timeout_s without a commit that moved its stop point by progress_m,
  /// or no committed stop came progress_m nearer the goal for approach_timeout_s; else kActive.
  OnlineOutcome check(double now, std::string* why) const;

  /// The committed trajectory flown now and its start time (s); empty before the first accept().
  const CoupledTrajectory& committed() const { return committed_; }
  double committedStart() const { return committed_start_; }
  /// s, the solve latency to plan for: 1.5 x the largest of the last solve times (0 at first).
  double leadTime() const { return lead_estimate_s_; }
  int replans() const { return replans_; }
  int looks() const { return looks_total_; }  ///< turns to look committed for this goal

 private:
  /// The plan on `map` with occupied cells grown (plan_keeps_commit_margin) and unknown space
  /// near the start occupied (near_unknown_radius_m), else without the growth, else with
  /// unknown space free; all the attempts within `cap_s` (s) of solve time together. A map
  /// whose plan failed is left out of the replans that start before its RetryBackoff (t0, s).
  PlanResult planOptimistic(const CoupledPlanner& planner, double cap_s, double t0, const PlanRequest& request,
                            const am_mapping::OccupancyMap& map);

  /// Replaces the step's plan and commitment by a plan with plan_margin_m when the step's plan
  /// grazes an occupied cell and the new one commits further (with a back-off after one that
  /// did not).
  void considerMarginPlan(const CoupledPlanner& margin_planner, const PlanRequest& request,
                          const am_mapping::OccupancyMap& map, OnlineStep* step);
  /// Replaces the step's plan by the rest of the previous optimistic plan when that is still
  /// valid from `start` and not clearly worse (keep_route_m).
  void considerKeepingRoute(const StartState& start, const am_mapping::OccupancyMap& map, const DynamicLimits& limits,
                            OnlineStep* step) const;
  /// Replaces a step that does not move the robot by a turn or a move to look, or keeps the
  /// look flown now.
  void considerLook(const StartState& start, const am_mapping::OccupancyMap& map, const DynamicLimits& limits,
                    OnlineStep* step);
  /// Makes the step a turn in place that shows `cell`, when one does and its hull is known free.
  bool turnToLook(const StartState& start, const am_mapping::OccupancyMap& map, const DynamicLimits& limits,
                  const Eigen::Vector3d& cell, OnlineStep* step) const;
  /// Makes the step a move to a nearby pose that shows the step's contact cell
  /// (look_back_max_m), when one's hull is known free and the cell was not looked at so before.
  void considerViewpoint(const StartState& start, const am_mapping::OccupancyMap& map, const DynamicLimits& limits,
                         OnlineStep* step) const;
  /// True when the plan first meets unknown space at a cell the sensor's view (less
  /// look_view_margin_rad) does not hold from `start`.
  bool contactOutOfView(const StartState& start, const Commitment& c) const;
  /// The turn (rad) from `yaw` at `position` that shows `cell` (the view's, with
  /// look_view_margin_rad to spare if it can; facing it when all round); false when no yaw does.
  bool lookTurn(const Eigen::Vector3d& position, double yaw, const Eigen::Vector3d& cell, double* turn) const;
  /// Marks a committed step whose stop is at the goal within arrive_tolerance_m as committed to it.
  void considerArrival(OnlineStep* step) const;

  RobotConfig robot_;
  RecedingHorizonConfig config_;
  uint32_t goal_id_{0};
  EeGoal goal_;
  bool active_{false};
  CoupledTrajectory committed_;
  double committed_start_{0.0};
  CoupledTrajectory route_;       ///< the optimistic plan of the last accepted commit (not a look)
  double route_start_{0.0};       ///< s, its start time
  bool has_route_{false};
  double best_stop_distance_m_{0.0};  ///< distance of the best committed stop's end-effector to the goal
  bool has_stop_{false};
  Eigen::Vector3d last_stop_{Eigen::Vector3d::Zero()};  ///< m, body stop point of the last progress
  double stall_clock_s_{0.0};         ///< s, when the last progress stops moving the robot
  double approach_clock_s_{0.0};      ///< s, when a committed stop last came progress_m nearer the goal
  int occupied_count_{0};
  double lead_estimate_s_{0.0};
  double recent_solve_s_[4]{0.0, 0.0, 0.0, 0.0};
  int replans_{0};
  int looks_{0};            ///< turns to look since the last commit that moved the robot
  int looks_total_{0};
  double look_until_s_{-1.0};  ///< s, end of the turn to look flown now
  double viewpoint_until_s_{-1.0};  ///< s, end of the move to look flown now (look_back_max_m)
  std::vector<Eigen::Vector3d> viewed_cells_;  ///< m, cells moved to look at (once each)
  RetryBackoff margin_retry_;  ///< the margin plan (plan_margin_m) after one that did not help
  RetryBackoff grown_retry_;   ///< the plan on the grown map (plan_keeps_commit_margin) after one that failed
  RetryBackoff near_retry_;    ///< the plan with unknown space near the start occupied, likewise
};

/// A turn in place from `start` (at rest) to yaw `yaw_to` (rad): position and joints held, the
/// yaw rest to rest within yaw_rate_max (rad/s): a quintic (at least 0.2 s) for a small turn,
/// else a cubic ramp of the rate over kLookRampS, the rate held, and the mirrored ramp down, so
/// that a long turn takes |turn| / yaw_rate_max + kLookRampS (a quintic would take 1.875 x
/// as long: its rate peaks at mid-turn only).
CoupledTrajectory lookTrajectory(const StartState& start, double yaw_to, double yaw_rate_max);
/// A straight move from `start` (at rest) to `position` (m) and yaw `yaw_to` (rad), joints held:
/// position and yaw quintics of one duration, rest to rest (rate and acceleration 0 at both
/// ends), the shortest at which speed, acceleration (the smallest axis limits, along the line)
/// and yaw rate keep within `limits`.
CoupledTrajectory moveToLookTrajectory(const StartState& start, const Eigen::Vector3d& position, double yaw_to,
                                       const DynamicLimits& limits);
constexpr double kLookRampS = 1.0;  ///< s, ramp of the yaw rate at each end of a long turn to look

}  // namespace am_planning
