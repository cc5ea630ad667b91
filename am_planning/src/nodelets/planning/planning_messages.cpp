#include "am_planning/nodelets/planning/planning_messages.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <sstream>

namespace am_planning::ros_adapter {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

Eigen::Vector3d vec(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d vec(const geometry_msgs::Vector3& p) { return {p.x, p.y, p.z}; }

std::string str(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

void set(std::string* why, const std::string& text) {
  if (why) *why = text;
}

}  // namespace

bool goalFromPose(const geometry_msgs::PoseStamped& pose, DirectionMode mode, Envelope envelope, GoalRequest* out,
                  std::string* why) {
  const Eigen::Vector3d p = vec(pose.pose.position);
  const auto& o = pose.pose.orientation;
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  if (!finite(p) || !std::isfinite(q.norm())) {
    set(why, "goal pose is not finite");
    return false;
  }
  if (q.norm() < 1e-6) {
    if (mode == DirectionMode::kFixed) {
      set(why, "goal orientation is the zero quaternion, so it has no approach direction");
      return false;
    }
    q = Eigen::Quaterniond::Identity();
  } else if (std::abs(q.norm() - 1.0) > 1e-3) {
    std::ostringstream s;
    s << "goal orientation quaternion has norm " << q.norm() << ", not 1 (a broken publisher?)";
    set(why, s.str());
    return false;
  }
  out->frame_id = pose.header.frame_id;
  out->envelope = envelope;
  out->goal = EeGoal();
  out->goal.position = p;
  out->goal.mode = mode;
  out->goal.direction = q.normalized().toRotationMatrix().col(0);
  return true;
}

bool goalFromMsg(const am_msgs::EeGoal& msg, GoalRequest* out, std::string* why) {
  if (msg.direction_mode > am_msgs::EeGoal::DIRECTION_RANGE) {
    set(why, "direction_mode " + std::to_string(msg.direction_mode) + " is not one of DIRECTION_NONE/FIXED/RANGE");
    return false;
  }
  if (msg.envelope > am_msgs::EeGoal::ENVELOPE_SPHERE) {
    set(why, "envelope " + std::to_string(msg.envelope) + " is not one of ENVELOPE_POLYHEDRON/SPHERE");
    return false;
  }
  EeGoal g;
  g.position = vec(msg.position);
  g.mode = static_cast<DirectionMode>(msg.direction_mode);
  if (!finite(g.position)) {
    set(why, "goal position is not finite");
    return false;
  }
  if (g.mode == DirectionMode::kFixed) {
    const Eigen::Vector3d d = vec(msg.direction);
    if (!finite(d) || d.norm() < 1e-6) {
      set(why, "fixed goal direction " + str(d) + " is zero or not finite");
      return false;
    }
    g.direction = d.normalized();
  } else if (g.mode == DirectionMode::kRange) {
    g.direction_min = vec(msg.direction_min);
    g.direction_max = vec(msg.direction_max);
    if (!finite(g.direction_min) || !finite(g.direction_max) ||
        (g.direction_min.array() > g.direction_max.array()).any()) {
      set(why, "direction range min " + str(g.direction_min) + " max " + str(g.direction_max) +
                   " is not finite or has min > max");
      return false;
    }
  }
  out->goal = g;
  out->envelope = static_cast<Envelope>(msg.envelope);
  out->frame_id = msg.header.frame_id;
  return true;
}

bool storeOdometry(const nav_msgs::Odometry& odom, const ros::Time& received, MeasuredState* state, std::string* why) {
  const auto& p = odom.pose.pose.position;
  const auto& o = odom.pose.pose.orientation;
  const auto& v = odom.twist.twist.linear;
  const Eigen::Vector3d position(p.x, p.y, p.z);
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  const Eigen::Vector3d v_body(v.x, v.y, v.z);
  if (!finite(position) || !finite(v_body) || !std::isfinite(q.norm()) || q.norm() < 1e-6) {
    set(why, "odometry is not finite or has a zero quaternion");
    return false;
  }
  q.normalize();
  state->has_odom = true;
  state->odom_stamp = odom.header.stamp.isZero() ? received : odom.header.stamp;
  state->odom_frame = odom.header.frame_id;
  state->position = position;
  state->orientation = q;
  state->velocity = q * v_body;  // body (FLU) -> world (ENU)
  return true;
}

bool storeJointState(const sensor_msgs::JointState& js, const std::vector<std::string>& names,
                     const ros::Time& received, MeasuredState* state, std::string* why) {
  const int n = static_cast<int>(names.size());
  if (n < 1 || n > kMaxJoints) {
    set(why, "joint_names must name 1 to " + std::to_string(kMaxJoints) + " joints");
    return false;
  }
  JointVector q(n), rate = JointVector::Zero(n);
  for (int j = 0; j < n; ++j) {
    size_t k = 0;
    while (k < js.name.size() && js.name[k] != names[j]) ++k;
    if (k == js.name.size() || k >= js.position.size()) {
      set(why, "joint '" + names[j] + "' is not in the joint state");
      return false;
    }
    q(j) = js.position[k];
    if (k < js.velocity.size()) rate(j) = js.velocity[k];
  }
  if (!q.allFinite() || !rate.allFinite()) {
    set(why, "joint state is not finite");
    return false;
  }
  state->has_joints = true;
  state->joints_stamp = js.header.stamp.isZero() ? received : js.header.stamp;
  state->joints = q;
  state->joint_rates = rate;
  return true;
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

StartChoice chooseStart(const MeasuredState& measured, const ActivePlan& active, const ros::Time& t0,
                        const RobotConfig& robot, double tolerance) {
  StartChoice c;
  if (active.valid && !active.trajectory.empty()) {
    const double t = std::max(0.0, (t0 - active.start).toSec());
    const CoupledState ref = active.trajectory.sample(robot, t);
    const double deviation = (ref.position - measured.position).norm();
    if (deviation <= tolerance) {
      c.from_reference = true;
      c.in_motion = t < active.trajectory.duration();
      c.start = startStateFrom(ref);
      if (!c.in_motion) {  // the reference holds its end state: exactly at rest
        c.start.velocity.setZero();
        c.start.acceleration.setZero();
        c.start.yaw_rate = 0.0;
        c.start.joint_rates.setZero();
      }
      return c;
    }
    std::ostringstream note;
    note << "robot is " << deviation << " m from the reference (tolerance " << tolerance
         << " m): planning from the measured state";
    c.note = note.str();
  }
  c.start.position = measured.position;
  c.start.yaw = yawOf(measured.orientation);
  c.start.joints = measured.joints;
  c.start.joint_rates = JointVector::Zero(measured.joints.size());  // at rest, whatever the arm's joints
  return c;
}

ActivePlan flownPlan(const std::deque<ActivePlan>& recent, const BridgeReport& report, const ros::Time& now,
                     double grace, std::string* note) {
  if (recent.empty()) return ActivePlan{};
  const ActivePlan& newest = recent.back();
  const double age = (now - newest.published).toSec();  // < 0: the clock jumped back, no grace
  if (!report.known || report.plan_id == newest.plan_id || (age >= 0.0 && age < grace)) return newest;
  for (auto it = recent.rbegin(); it != recent.rend(); ++it)
    if (it->plan_id == report.plan_id) {
      set(note, "the bridge flies plan " + std::to_string(report.plan_id) + ", not plan " +
                    std::to_string(newest.plan_id) + " (refused): replanning from plan " +
                    std::to_string(report.plan_id));
      return *it;
    }
  set(note, "the bridge flies no plan of ours (it reports " + std::to_string(report.plan_id) + ", ours is " +
                std::to_string(newest.plan_id) + "): planning from the measured state");
  return ActivePlan{};
}

am_msgs::PlanResult failureResult(uint32_t goal_id, uint8_t status, const std::string& reason,
                                  const std::string& frame_id, const ros::Time& stamp) {
  am_msgs::PlanResult r;
  r.header.frame_id = frame_id;
  r.header.stamp = stamp;
  r.goal_id = goal_id;
  r.status = status;
  r.reason = reason;
  r.ee_final_direction.x = 1.0;
  return r;
}

am_msgs::PlanResult resultToMsg(uint32_t goal_id, const PlanResult& result, const RobotConfig& robot,
                                const std::string& frame_id, const ros::Time& stamp) {
  am_msgs::PlanResult r = failureResult(goal_id, static_cast<uint8_t>(result.status), result.reason, frame_id, stamp);
  const PlanStats& s = result.stats;
  r.stats.corridor_time_ms = s.corridor_time_ms;
  r.stats.nlp_time_ms = s.nlp_time_ms;
  r.stats.total_time_ms = s.total_time_ms;
  r.stats.iterations = static_cast<uint32_t>(std::max(0, s.iterations));
  r.stats.segments = static_cast<uint32_t>(std::max(0, s.segments));
  r.stats.cost_x = s.cost_x;
  r.stats.cost_psi = s.cost_psi;
  r.stats.cost_theta = s.cost_theta;
  r.stats.arrival_time_s = s.arrival_time_s;
  r.stats.path_length_m = s.path_length_m;
  r.stats.min_clearance_m = s.min_clearance_m;
  r.stats.max_violation = s.max_violation;
  r.stats.audit_violation = s.audit_violation;
  r.stats.audit_passed = s.audit.samples > 0 && s.audit_violation.empty();
  r.stats.audit_dt_s = s.audit.dt;
  r.stats.audit_min_box_separation_m = s.audit.min_box_separation_m;
  r.stats.audit_min_voxel_separation_m = s.audit.min_voxel_separation_m;
  r.stats.audit_repairs = static_cast<uint32_t>(std::max(0, s.audit_repairs));
  r.stats.search_clearance_m = s.search_clearance_m;
  r.stats.corridor_attempts = static_cast<uint32_t>(std::max(0, s.corridor_attempts));
  r.stats.corridor_regrown = s.corridor_regrown;
  r.stats.audit_time_ms = s.audit_time_ms;
  r.stats.windows = static_cast<uint32_t>(std::max(0, s.windows));
  r.stats.window_refit = s.window_refit;
  if (result.ok() && !result.trajectory.empty()) {
    const CoupledState end = result.trajectory.sample(robot, result.trajectory.duration());
    r.ee_final_position = tf2::toMsg(end.ee_position);
    tf2::toMsg(end.ee_direction, r.ee_final_direction);
  }
  return r;
}

bool goalToFrame(const tf2_ros::Buffer& tf, const std::string& frame, GoalRequest* r, std::string* why) {
  if (r->frame_id.empty() || r->frame_id == frame) return true;
  geometry_msgs::TransformStamped T_F_G;
  try {
    T_F_G = tf.lookupTransform(frame, r->frame_id, ros::Time(0), ros::Duration(0.5));
  } catch (const tf2::TransformException& e) {
    *why = "cannot transform the goal from '" + r->frame_id + "' to '" + frame + "': " + e.what();
    return false;
  }
  const Eigen::Isometry3d T = tf2::transformToEigen(T_F_G);
  r->goal.position = T * r->goal.position;
  r->goal.direction = T.linear() * r->goal.direction;
  if (r->goal.mode == DirectionMode::kRange && !T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9)) {
    *why = "a direction range must be given in '" + frame + "' (it is not invariant under rotation)";
    return false;
  }
  r->frame_id = frame;
  return true;
}

}  // namespace am_planning::ros_adapter
