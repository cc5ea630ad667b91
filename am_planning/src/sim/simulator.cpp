#include "am_planning/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace am_planning {
namespace {

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

/// Rotation with body z along `z_axis` and heading `yaw` (same construction as flatness).
Eigen::Matrix3d attitudeFromAxis(const Eigen::Vector3d& z_axis, double yaw) {
  const Eigen::Vector3d x_c(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_b = z_axis.cross(x_c).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y_b.cross(z_axis);
  R.col(1) = y_b;
  R.col(2) = z_axis;
  return R;
}

}  // namespace

std::string SimulatorConfig::validate() const {
  std::ostringstream why;
  why << robot.validate();
  auto positive = [&why](const char* name, double v) {
    if (!(v > 0.0 && std::isfinite(v))) why << name << " must be > 0 (got " << v << "); ";
  };
  positive("physics_dt", physics_dt);
  if (!(command_latency_s >= 0.0 && command_latency_s < 1.0)) why << "command_latency_s must be in [0, 1) s; ";
  if (physics_dt > 0.02) why << "physics_dt must be <= 0.02 s (got " << physics_dt << "); ";
  positive("max_catch_up_s", max_catch_up_s);
  positive("pos_gain", pos_gain);
  positive("vel_gain", vel_gain);
  if (!(vel_integral_gain >= 0.0)) why << "vel_integral_gain must be >= 0; ";
  positive("max_velocity", max_velocity);
  if (!(max_tilt > 0.0 && max_tilt < 1.4)) why << "max_tilt must be in (0, 1.4) rad (got " << max_tilt << "); ";
  if (!(max_thrust_to_weight > 1.0)) why << "max_thrust_to_weight must be > 1 (got " << max_thrust_to_weight << "); ";
  if (!(drag >= 0.0)) why << "drag must be >= 0; ";
  positive("attitude_time_constant", attitude_time_constant);
  positive("thrust_time_constant", thrust_time_constant);
  positive("yaw_gain", yaw_gain);
  positive("yaw_time_constant", yaw_time_constant);
  positive("max_yaw_rate", max_yaw_rate);
  positive("offboard_min_rate_hz", offboard_min_rate_hz);
  positive("offboard_window_s", offboard_window_s);
  positive("servo_gain", servo_gain);
  const int dof = robot.dof();
  if (servo_max_rate.size() != dof || initial_joints.size() != dof)
    why << "servo_max_rate and initial_joints need one entry per joint of the arm (" << dof << "; got "
        << servo_max_rate.size() << ", " << initial_joints.size() << "); ";
  for (int j = 0; j < std::min<int>(dof, static_cast<int>(servo_max_rate.size())); ++j)
    positive(("servo_max_rate[" + std::to_string(j) + "]").c_str(), servo_max_rate(j));
  if (!initial_position.allFinite()) why << "initial_position must be finite; ";
  for (int j = 0; j < std::min<int>(dof, static_cast<int>(initial_joints.size())); ++j)
    if (!(initial_joints(j) >= robot.jointMin()(j) && initial_joints(j) <= robot.jointMax()(j)))
      why << "initial_joints[" << j << "] = " << initial_joints(j) << " outside the joint limits; ";
  return why.str();
}

Simulator::Simulator(SimulatorConfig config, double now)
    : config_(std::move(config)), mass_(config_.robot.multirotor_mass + config_.robot.arm_mass) {
  state_.time = now;
  state_.position = config_.initial_position;
  state_.yaw = config_.initial_yaw;
  state_.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(config_.initial_yaw, Eigen::Vector3d::UnitZ()));
  state_.thrust = mass_ * kGravity;  // starts hovering
  state_.joints = config_.initial_joints;
  state_.joint_rates = JointVector::Zero(config_.initial_joints.size());
  hold_position_ = state_.position;
  hold_yaw_ = state_.yaw;
}

void Simulator::commandMultirotor(const MultirotorSetpoint& sp, double now) {
  pending_.emplace_back(now + config_.command_latency_s, sp);
}

Simulator::JointCommandResult Simulator::commandJoints(const JointCommand& cmd, double now) {
  if (cmd.times.empty() || cmd.times.size() != cmd.positions.size() ||
      (!cmd.velocities.empty() && cmd.velocities.size() != cmd.positions.size()))
    return JointCommandResult::kMalformed;
  for (std::size_t i = 0; i < cmd.times.size(); ++i)
    if (!(cmd.times[i] > (i == 0 ? 0.0 : cmd.times[i - 1])) || !cmd.positions[i].allFinite() ||
        cmd.positions[i].size() != state_.joints.size() ||
        (!cmd.velocities.empty() && cmd.velocities[i].size() != state_.joints.size()))
      return JointCommandResult::kMalformed;
  if (config_.servo_drop_while_moving && has_joint_cmd_ && now < joint_cmd_start_ + joint_cmd_.times.back())
    return JointCommandResult::kDroppedWhileMoving;
  joint_cmd_ = cmd;
  joint_cmd_start_ = now;
  joint_cmd_origin_ = state_.joints;
  has_joint_cmd_ = true;
  return JointCommandResult::kAccepted;
}

bool Simulator::offboardAt(double t) {
  while (!setpoint_times_.empty() && setpoint_times_.front() < t - config_.offboard_window_s) setpoint_times_.pop_front();
  const double rate = static_cast<double>(setpoint_times_.size()) / config_.offboard_window_s;
  return has_setpoint_ && rate > config_.offboard_min_rate_hz;
}

JointVector Simulator::jointTarget(double t, JointVector* rate_ff) const {
  rate_ff->setZero(state_.joints.size());
  if (!has_joint_cmd_) return state_.joints;
  const JointCommand& c = joint_cmd_;
  const double tau = t - joint_cmd_start_;
  if (tau >= c.times.back()) return c.positions.back();
  double t0 = 0.0;
  JointVector q0 = joint_cmd_origin_;
  for (std::size_t i = 0; i < c.times.size(); ++i) {
    if (tau <= c.times[i]) {
      const double r = std::clamp((tau - t0) / (c.times[i] - t0), 0.0, 1.0);
      if (!c.velocities.empty()) *rate_ff = c.velocities[i];
      return q0 + r * (c.positions[i] - q0);
    }
    t0 = c.times[i];
    q0 = c.positions[i];
  }
  return c.positions.back();
}

void Simulator::advance(double now) {
  if (now < state_.time - config_.physics_dt) {
    // The clock went backwards (a /clock reset): move every stored time with it, so the
    // vehicle carries on from its state instead of freezing until the old time comes back.
    const double shift = now - state_.time;
    state_.time = now;
    for (auto& p : pending_) p.first += shift;
    for (double& t : setpoint_times_) t += shift;
    joint_cmd_start_ += shift;
  }
  if (now - state_.time > config_.max_catch_up_s) state_.time = now - config_.max_catch_up_s;
  while (state_.time + config_.physics_dt <= now) step(config_.physics_dt);
}

void Simulator::step(double dt) {
  const double t = state_.time + dt;
  while (!pending_.empty() && pending_.front().first <= t) {
    setpoint_ = pending_.front().second;
    setpoint_times_.push_back(pending_.front().first);
    has_setpoint_ = true;
    pending_.pop_front();
  }
  const bool offboard = offboardAt(t) && !pilot_override_;
  if (state_.offboard && !offboard) {  // stream lost or pilot in control: hold here
    hold_position_ = state_.position;
    hold_yaw_ = state_.yaw;
  }
  state_.offboard = offboard;
  MultirotorSetpoint sp;
  if (offboard) {
    sp = setpoint_;
  } else {
    sp.position = hold_position_;
    sp.yaw = hold_yaw_;
  }

  // Position -> velocity -> acceleration, with feed-forward.
  Eigen::Vector3d v_cmd = sp.use_velocity ? sp.velocity : Eigen::Vector3d::Zero();
  if (sp.use_position) v_cmd += config_.pos_gain * (sp.position - state_.position);
  v_cmd = clampNorm(v_cmd, config_.max_velocity);
  const Eigen::Vector3d v_err = v_cmd - state_.velocity;
  vel_integral_ = clampNorm(vel_integral_ + config_.vel_integral_gain * v_err * dt, 2.0);
  Eigen::Vector3d a_cmd = config_.vel_gain * v_err + vel_integral_;
  if (sp.use_acceleration) a_cmd += sp.acceleration;

  // Thrust vector with tilt and thrust limits.
  Eigen::Vector3d f = mass_ * (a_cmd + Eigen::Vector3d(0, 0, kGravity));
  f.z() = std::max(f.z(), 0.1 * mass_ * kGravity);
  const double horiz = f.head<2>().norm(), max_horiz = f.z() * std::tan(config_.max_tilt);
  if (horiz > max_horiz) f.head<2>() *= max_horiz / horiz;
  const double thrust_cmd = std::min(f.norm(), config_.max_thrust_to_weight * mass_ * kGravity);
  const Eigen::Vector3d axis_cmd = f.normalized();

  // Inner-loop lags.
  thrust_axis_ = (thrust_axis_ + (axis_cmd - thrust_axis_) * (dt / config_.attitude_time_constant)).normalized();
  state_.thrust += (thrust_cmd - state_.thrust) * (dt / config_.thrust_time_constant);
  double yaw_rate_cmd = sp.use_yaw_rate ? sp.yaw_rate : 0.0;
  if (sp.use_yaw) yaw_rate_cmd += config_.yaw_gain * wrapAngle(sp.yaw - state_.yaw);
  yaw_rate_cmd = std::clamp(yaw_rate_cmd, -config_.max_yaw_rate, config_.max_yaw_rate);
  yaw_rate_ += (yaw_rate_cmd - yaw_rate_) * (dt / config_.yaw_time_constant);

  // Translational dynamics (semi-implicit Euler), ground at z = 0.
  state_.acceleration = state_.thrust / mass_ * thrust_axis_ - Eigen::Vector3d(0, 0, kGravity) - config_.drag * state_.velocity;
  state_.velocity += state_.acceleration * dt;
  state_.position += state_.velocity * dt;
  if (state_.position.z() < 0.0) {
    state_.position.z() = 0.0;
    state_.velocity.z() = std::max(0.0, state_.velocity.z());
  }
  state_.yaw = wrapAngle(state_.yaw + yaw_rate_ * dt);
  const Eigen::Matrix3d R_prev = state_.orientation.toRotationMatrix();
  const Eigen::Matrix3d R = attitudeFromAxis(thrust_axis_, state_.yaw);
  const Eigen::AngleAxisd delta(R_prev.transpose() * R);
  state_.angular_velocity_body = delta.axis() * (delta.angle() / dt);
  state_.orientation = Eigen::Quaterniond(R).normalized();

  // Servos.
  JointVector rate_ff;
  const JointVector target = jointTarget(t, &rate_ff);
  for (int j = 0; j < state_.joints.size(); ++j) {
    double rate = rate_ff(j) + config_.servo_gain * (target(j) - state_.joints(j));
    rate = std::clamp(rate, -config_.servo_max_rate(j), config_.servo_max_rate(j));
    double q = state_.joints(j) + rate * dt;
    q = std::clamp(q, config_.robot.arm.joints[static_cast<size_t>(j)].lower, config_.robot.arm.joints[static_cast<size_t>(j)].upper);
    state_.joint_rates(j) = (q - state_.joints(j)) / dt;
    state_.joints(j) = q;
  }
  state_.time = t;
}

Eigen::Vector3d Simulator::endEffectorPosition() const {
  return state_.position + state_.orientation * armForwardKinematics(config_.robot, state_.joints).endEffector();
}

}  // namespace am_planning
