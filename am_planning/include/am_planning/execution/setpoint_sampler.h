// Setpoint sampler of the bridge: turns the active coupled trajectory into the setpoint to
// stream now, or a hold setpoint with the reason. ROS-free; every time is passed in (s, on
// one clock, e.g. ROS time in seconds), nothing reads a clock here.
// Frames: positions in the world frame (`map`, ENU), yaw from +x counter-clockwise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>

#include "am_planning/model/plan_request.h"
#include "am_planning/safety/trajectory_guard.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

struct SamplerConfig {
  /// s: a trajectory whose start (tau = 0) already lies further in the past than this when
  /// it is offered is refused (its beginning would be skipped with a jump).
  double max_start_lag_s{0.5};
  /// s: odometry older than this is stale: hold, drop the active trajectory, refuse new ones.
  double odom_timeout_s{0.5};
  /// s: once joint states were received, older ones are stale: the same as stale odometry
  /// (the coupled trajectory is abandoned, body and arm hold at the reference, new ones are
  /// refused), so the arm never moves on without feedback.
  double joint_state_timeout_s{0.5};
  /// The safety envelope every offered trajectory and every setpoint is checked against
  /// (geofence, limits, joint limits, start offsets; joint setpoints are clamped to the joint
  /// limits). A trajectory starting further than guard.max_start_offset_m from the odometry
  /// while holding is refused too.
  TrajectoryGuardConfig guard;

  /// Empty when valid, else the reason naming the field and value.
  std::string validate() const;
};

/// What to stream this cycle.
struct Setpoint {
  bool valid{false};     ///< false: nothing is known to hold yet (no odometry) -> publish nothing
  bool tracking{false};  ///< true: sampled from the active trajectory; false: hold
  std::string status;    ///< "tracking plan <id> (T = <duration> s)[, plan <id> queued]" or "hold: <reason>"
  uint32_t plan_id{0};   ///< of the trajectory tracked (or last tracked)
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      ///< m
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< m/s
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2
  double yaw{0.0};       ///< rad
  double yaw_rate{0.0};  ///< rad/s
  /// true: a hold that follows the odometry because the FCU is not in OFFBOARD (not flown;
  /// exempt from the setpoint step check)
  bool follows_vehicle{false};
  bool has_joints{false};  ///< false until a joint state or a trajectory gave the arm a pose
  JointVector joints;       ///< rad, one per joint (with has_joints)
  JointVector joint_rates;  ///< rad/s
};

/// Arm command at one instant (for the streamed short joint trajectories).
struct JointPoint {
  JointVector position;  ///< rad, one per joint
  JointVector velocity;  ///< rad/s
};

class SetpointSampler {
 public:
  /// Throws std::invalid_argument when config.validate() fails.
  explicit SetpointSampler(SamplerConfig config);

  /// Offers a trajectory whose tau = 0 is at `start` (s). Returns "" when accepted, else the
  /// reason it was refused whole (the sampler keeps doing what it did). Refused: odometry
  /// stale, FCU not in OFFBOARD, start too far in the past, any failure of
  /// TrajectoryGuard::checkTrajectory (checked whole, densely), a start that does not match
  /// the command streamed at the takeover (TrajectoryGuard::checkStart) or, from a hold, lies
  /// further than guard.max_start_offset_m from the odometry. An accepted trajectory takes
  /// over at max(start, now), replacing the active one (or the hold) then; until a future
  /// start the current command goes on. Future starts queue: each queued trajectory takes over
  /// at its own start (so a replan of a queued plan, starting later, continues it); one that
  /// starts no later than a queued one drops that one and every one queued after it.
  std::string offerTrajectory(CoupledTrajectory trajectory, uint32_t plan_id, double start, double now);

  /// Latest multirotor odometry: position (m) and yaw (rad), measured at `stamp` (s).
  void updateOdometry(const Eigen::Vector3d& position, double yaw, double stamp);
  /// Flight-controller mode (e.g. from /mavros/state). Once known: while the FCU is not in
  /// OFFBOARD (pilot or failsafe in control) the hold follows the odometry, so engaging
  /// OFFBOARD keeps the vehicle where it is; an active trajectory is abandoned, new ones are
  /// refused. Never called: no such gating (setups without a mode report).
  void updateFcuMode(bool offboard);
  /// Latest arm joint angles (rad) measured (or received) at `stamp` (s).
  void updateJoints(const JointVector& joints, double stamp);

  /// The setpoint for time `now`; ends the active trajectory when now is past its end and
  /// drops it when the odometry has gone stale. Time going backwards (a /clock reset) abandons
  /// the trajectory and holds the last setpoint. Call once per cycle: each setpoint is checked
  /// against the previous one (TrajectoryGuard::checkStep); one that jumps further than the
  /// limits allow is never returned: the trajectory is abandoned and the previous setpoint
  /// held instead.
  Setpoint sample(double now);

  /// The arm command at time t (s) consistent with the last sample(): the active trajectory
  /// (clamped to its end) or the hold joints. False when no arm pose is known yet.
  bool jointsAt(double t, JointPoint* point) const;

  bool tracking() const { return active_; }
  /// The plan whose reference is (or will be) commanded: the last accepted trajectory while
  /// queued, tracked, or held at its end after finishing; 0 once a fault abandoned it (stale
  /// input, FCU left OFFBOARD, a refused setpoint jump) or before any. Planners plan from a
  /// reference only while it is this plan.
  uint32_t committedPlan() const { return committed_plan_; }
  /// Setpoints refused by the step check since construction.
  uint64_t setpointJumpsRefused() const { return jumps_refused_; }
  const SamplerConfig& config() const { return config_; }

  /// Live envelope (issue 21): trajectories offered from now on are checked whole against
  /// `live` (v_max, a_max, yaw_rate_max) instead of the limits loaded in config.guard; the one
  /// flown and those already queued are not re-judged, and every streamed setpoint stays checked
  /// against the loaded limits (the loosest the envelope may be). "" when accepted, else the
  /// reason (checkTightening: no value above the loaded one) and the envelope stays as it was.
  std::string setLiveLimits(const DynamicLimits& live);
  /// The limits trajectories are offered against now (config.guard's until setLiveLimits()).
  DynamicLimits liveLimits() const;
  /// The limits loaded at start (config.guard's).
  DynamicLimits loadedLimits() const;

 private:
  Setpoint compute(double now);
  void timeJumpedBack(double now);
  /// Drops the active and queued trajectory and holds the last returned setpoint.
  void holdLastSetpoint();
  void holdAt(const CoupledState& s);
  CoupledState commandAt(double t) const;
  void activate(CoupledTrajectory trajectory, uint32_t plan_id, double start);
  /// Odometry and (once seen) joint states fresh; else false with the reason.
  bool stateFresh(double now, std::string* why) const;
  JointVector clampJoints(const JointVector& q) const;

  SamplerConfig config_;
  TrajectoryGuard guard_;        ///< the loaded envelope: takeovers and every streamed setpoint
  TrajectoryGuard offer_guard_;  ///< the live envelope: whole trajectories when offered

  bool has_odom_{false};
  Eigen::Vector3d odom_position_{Eigen::Vector3d::Zero()};
  double odom_yaw_{0.0};
  double odom_stamp_{0.0};
  bool fcu_known_{false};
  bool fcu_offboard_{false};
  bool has_joint_state_{false};
  JointVector joint_state_;  ///< rad (with has_joint_state_)
  double joint_stamp_{0.0};

  bool active_{false};
  CoupledTrajectory trajectory_;
  double start_{0.0};
  uint32_t plan_id_{0};

  /// Accepted trajectories that start in the future, in start order. Each takes over at its
  /// start, so a replan of a queued plan continues it (receding horizon with a lead time
  /// longer than the replan period, issue 18); one offered to start no later than a queued one
  /// replaces that one and every one after it.
  struct Queued {
    CoupledTrajectory trajectory;
    double start{0.0};
    uint32_t id{0};
  };
  std::deque<Queued> queue_;
  bool queued() const { return !queue_.empty(); }
  uint32_t queuedId() const { return queue_.empty() ? 0 : queue_.back().id; }

  bool has_hold_{false};         ///< hold pose known (first odometry or last command)
  bool has_hold_joints_{false};
  Eigen::Vector3d hold_position_{Eigen::Vector3d::Zero()};
  double hold_yaw_{0.0};
  JointVector hold_joints_;  ///< rad (with has_hold_joints_)
  std::string hold_reason_{"no trajectory yet"};

  // The last setpoint returned by sample(), for the step check.
  bool has_last_{false};
  Setpoint last_;
  double last_time_{0.0};
  uint64_t activations_{0};       ///< trajectories that took over
  uint64_t last_activations_{0};  ///< activations_ when last_ was sampled
  uint64_t jumps_refused_{0};
  uint32_t committed_plan_{0};
};

}  // namespace am_planning
