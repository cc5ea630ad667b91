// The bridge's own safety envelope, independent of the planner: every trajectory offered to
// the bridge is checked whole before its first setpoint, and every streamed setpoint against
// the previous one. A failing trajectory is refused whole (never truncated or clamped).
// ROS-free; Eigen only. Frames: world `map` (ENU), as the trajectories. Units: SI.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "am_planning/model/robot_model.h"
#include "am_planning/trajectory/coupled_trajectory.h"

namespace am_planning {

struct TrajectoryGuardConfig {
  /// m, world frame: the multirotor CoM (the hull centre) and the end-effector must stay in
  /// [geofence_min, geofence_max] per axis. No default: NaN fails validate().
  Eigen::Vector3d geofence_min{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Eigen::Vector3d geofence_max{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Eigen::Vector3d v_max{1.5, 1.5, 1.5};      ///< m/s per world axis
  Eigen::Vector3d a_max{1.0, 1.0, 1.0};      ///< m/s^2 per world axis
  double yaw_rate_max{0.1};                  ///< rad/s
  JointVector joint_rate_max{jointVector({0.2, 0.2})};  ///< rad/s, one per joint of robot's arm
  /// Fraction by which |v|, |a|, |yaw rate|, |joint rate| may exceed the limits above
  /// (0.05 = 5 %; the planner enforces the limits at its constraint samples only).
  double limit_tolerance{0.05};
  JointVector joint_min{jointVector({0.40, -1.0})};  ///< rad, one per joint (the arm's limits)
  JointVector joint_max{jointVector({3.14, 1.57})};  ///< rad
  double joint_limit_tolerance{1e-3};     ///< rad
  /// Where a trajectory takes over, it must match the command streamed then (the active
  /// trajectory or the hold) within these offsets.
  double max_start_offset_m{0.2};          ///< m, position
  double max_start_velocity_offset{0.3};   ///< m/s, velocity (norm)
  double max_start_yaw_offset{0.1};        ///< rad
  double max_start_joint_offset{0.1};      ///< rad, per joint
  /// Continuity across segment boundaries: largest jump of position (m), velocity (m/s),
  /// acceleration (m/s^2), yaw (rad), yaw rate (rad/s), joint angle (rad) and rate (rad/s).
  double max_boundary_jump{1e-3};
  double check_dt{0.01};         ///< s, dense check period (and the end, t = T)
  double max_duration_s{300.0};  ///< s, longer trajectories are refused (bounds the check's cost)
  int max_segments{200};         ///< more segments are refused
  int max_degree{15};            ///< higher polynomial degrees are refused
  RobotConfig robot;             ///< end-effector position (the arm's chain)

  /// Empty when valid, else the reason naming every bad field and its value.
  std::string validate() const;
};

/// Why a check failed.
enum class GuardFault {
  kNone = 0,
  kMalformed,      ///< dimensions, segment count or durations, degree, duration
  kNonFinite,      ///< a coefficient or a sampled value is NaN / inf
  kGeofence,       ///< CoM or end-effector outside the geofence
  kDynamicLimit,   ///< velocity, acceleration, yaw rate or joint rate beyond its limit
  kJointLimit,     ///< a joint angle beyond its limit
  kDiscontinuity,  ///< a jump at a segment boundary
  kStartOffset,    ///< does not start at the current command
  kSetpointJump,   ///< a setpoint further from the previous one than the limits allow
};
constexpr int kNumGuardFaults = 9;
const char* toString(GuardFault fault);

struct GuardCheck {
  GuardFault fault{GuardFault::kNone};
  std::string reason;  ///< e.g. "end-effector leaves the geofence at t = 2.31 s: z = 3.2 > 3.0 m"
  bool ok() const { return fault == GuardFault::kNone; }
};

class TrajectoryGuard {
 public:
  /// Throws std::invalid_argument when config.validate() fails.
  explicit TrajectoryGuard(TrajectoryGuardConfig config);

  /// The whole trajectory, densely (every check_dt and at T): structure and continuity, then
  /// every sample finite, CoM and end-effector inside the geofence, per-axis velocity and
  /// acceleration, yaw rate and joint rates within limit x (1 + limit_tolerance), joints
  /// within their limits. The first failure is returned.
  GuardCheck checkTrajectory(const CoupledTrajectory& trajectory) const;

  /// A trajectory taking over at its state `start` from the command `reference` streamed at
  /// that instant: position, velocity, yaw and joints within the max_start_* offsets.
  GuardCheck checkStart(const CoupledState& start, const CoupledState& reference) const;

  /// One setpoint `next`, dt seconds after `previous` was streamed: per axis the position
  /// moved at most v_max (1 + tol) dt, the yaw yaw_rate_max (1 + tol) dt, each joint
  /// joint_rate_max (1 + tol) dt; with `takeover` (a new trajectory took over between them)
  /// plus the max_start_* offsets. With `check_velocity` (both from trajectories) the velocity
  /// also changed by at most a_max (1 + tol) dt per axis (a hold's zero velocity is exempt:
  /// it is the designed fallback).
  GuardCheck checkStep(const CoupledState& previous, const CoupledState& next, double dt, bool takeover,
                       bool check_velocity) const;

  const TrajectoryGuardConfig& config() const { return config_; }

 private:
  GuardCheck checkStructure(const CoupledTrajectory& trajectory) const;
  GuardCheck checkBoundaries(const CoupledTrajectory& trajectory) const;
  GuardCheck checkSample(const CoupledState& s) const;

  TrajectoryGuardConfig config_;
};

/// Angle a - b wrapped to [-pi, pi].
double angleDifference(double a, double b);

}  // namespace am_planning
