// Simulator of the aerial manipulator standing in for PX4 + mavros + Dynamixel servos.
// ROS-free; every time is passed in (s). World `map` ENU (z up), body `base_link` FLU.
//
// Multirotor: a point mass (multirotor + arm mass) driven by a collective thrust along the
// body z axis, gravity and linear drag. A PX4-like cascaded controller turns the setpoint
// into a desired acceleration (position P -> velocity PI + velocity/acceleration feed-forward),
// then into a thrust vector with a tilt limit; the attitude (thrust axis) and the thrust
// follow their commands through first-order lags, which gives the tracking lag of a real
// vehicle. Yaw follows a P + feed-forward rate loop with a lag.
// Offboard: setpoints arriving above 2 Hz keep it in OFFBOARD; otherwise it holds the
// position where the stream stopped (AUTO.LOITER), as PX4's failsafe does.
// Servos: each joint tracks the streamed short joint trajectory (linear interpolation of
// its points + their velocities as feed-forward) with a P loop, a rate limit and the joint limits.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "am_planning/model/robot_model.h"

namespace am_planning {

struct SimulatorConfig {
  RobotConfig robot;  ///< mass = multirotor_mass + arm_mass; joint limits; arm geometry
  Eigen::Vector3d initial_position{-1.0, 0.0, 0.6};  ///< m
  double initial_yaw{0.0};                           ///< rad
  JointVector initial_joints{jointVector({0.6, -0.9})};  ///< rad, one per joint

  double physics_dt{0.005};       ///< s, fixed integration step
  double command_latency_s{0.08}; ///< s, setpoint transport + processing delay (mavlink, PX4 loop)
  double max_catch_up_s{0.2};     ///< s, larger gaps in time are skipped, not integrated
  // Position / velocity controller (per axis, PX4 MPC_* style).
  double pos_gain{1.0};           ///< 1/s, position error -> velocity
  double vel_gain{3.0};           ///< 1/s, velocity error -> acceleration
  double vel_integral_gain{0.3};  ///< 1/s^2
  double max_velocity{3.0};       ///< m/s, commanded velocity limit (norm)
  double max_tilt{0.6};           ///< rad, between thrust axis and vertical
  double max_thrust_to_weight{2.0};
  double drag{0.15};              ///< 1/s, linear drag (not known to the controller)
  // Inner loops.
  double attitude_time_constant{0.15};  ///< s, thrust axis lag
  double thrust_time_constant{0.08};    ///< s, collective thrust lag
  double yaw_gain{2.0};                 ///< 1/s
  double yaw_time_constant{0.10};       ///< s
  double max_yaw_rate{1.5};             ///< rad/s
  // Offboard detection.
  double offboard_min_rate_hz{2.0};     ///< setpoints strictly above this keep OFFBOARD
  double offboard_window_s{1.0};        ///< s, window over which the rate is counted
  // Servos.
  double servo_gain{25.0};              ///< 1/s
  JointVector servo_max_rate{jointVector({3.0, 3.0})};  ///< rad/s per joint (XM540 / XM430 at 12 V: ~3-4.8 rad/s)
  bool servo_drop_while_moving{true};   ///< drop joint trajectories arriving while one runs

  std::string validate() const;
};

/// A multirotor setpoint (values ENU); the use_* flags are the inverse of mavros' IGNORE bits.
struct MultirotorSetpoint {
  bool use_position{true}, use_velocity{false}, use_acceleration{false}, use_yaw{true}, use_yaw_rate{false};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      ///< m
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< m/s
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2
  double yaw{0.0};       ///< rad
  double yaw_rate{0.0};  ///< rad/s
};

/// A short joint trajectory as dynamixel_workbench takes it: points at times (s) after its
/// arrival (the workbench ignores header.stamp and starts from the present position).
struct JointCommand {
  std::vector<double> times;             ///< s from arrival, increasing, > 0
  std::vector<JointVector> positions;   ///< rad, one entry per joint
  std::vector<JointVector> velocities;  ///< rad/s (may be empty: none)
};

struct SimState {
  double time{0.0};  ///< s
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};   ///< m, CoM in map
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};   ///< m/s, map
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2, map
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< base_link in map
  Eigen::Vector3d angular_velocity_body{Eigen::Vector3d::Zero()};  ///< rad/s, base_link
  double yaw{0.0};        ///< rad
  double thrust{0.0};     ///< N
  JointVector joints;       ///< rad
  JointVector joint_rates;  ///< rad/s
  bool offboard{false};
};

class Simulator {
 public:
  explicit Simulator(SimulatorConfig config, double now = 0.0);

  /// A new multirotor setpoint received at `now` (s).
  void commandMultirotor(const MultirotorSetpoint& sp, double now);
  enum class JointCommandResult { kAccepted, kDroppedWhileMoving, kMalformed };
  /// A new joint trajectory received at `now`. Like dynamixel_workbench without MoveIt, it
  /// is dropped while the previous one is still being interpolated (servo_drop_while_moving).
  JointCommandResult commandJoints(const JointCommand& cmd, double now);

  /// Fault injection for tests: a pilot switches the FCU out of OFFBOARD (on) and back (off).
  /// While on, the vehicle ignores the setpoints and holds where it was (like LOITER).
  void setPilotOverride(bool on) { pilot_override_ = on; }

  /// Integrates up to `now` in fixed steps (gaps over max_catch_up_s are skipped; a clock
  /// that went backwards shifts every stored time by the jump, the state carries on).
  void advance(double now);

  const SimState& state() const { return state_; }
  /// End-effector position in map (m) and body-frame arm points.
  Eigen::Vector3d endEffectorPosition() const;
  const SimulatorConfig& config() const { return config_; }
  double mass() const { return mass_; }

 private:
  void step(double dt);
  bool offboardAt(double t);
  JointVector jointTarget(double t, JointVector* rate_ff) const;

  SimulatorConfig config_;
  double mass_;
  SimState state_;
  Eigen::Vector3d thrust_axis_{Eigen::Vector3d::UnitZ()};
  double yaw_rate_{0.0};
  Eigen::Vector3d vel_integral_{Eigen::Vector3d::Zero()};

  std::deque<std::pair<double, MultirotorSetpoint>> pending_;  ///< received, not yet effective
  MultirotorSetpoint setpoint_;
  bool has_setpoint_{false};
  std::deque<double> setpoint_times_;
  Eigen::Vector3d hold_position_;
  double hold_yaw_;
  bool pilot_override_{false};

  JointCommand joint_cmd_;
  double joint_cmd_start_{0.0};  ///< s, arrival of joint_cmd_
  bool has_joint_cmd_{false};
  JointVector joint_cmd_origin_;  ///< joints when the command arrived (its time 0)
};

}  // namespace am_planning
