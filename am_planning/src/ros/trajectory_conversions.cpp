#include "am_planning/ros/trajectory_conversions.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace am_planning::ros_conv {
namespace {

/// Highest number of coefficients over the segments of one signal.
int maxCoeffCount(const PiecewisePolynomial& p) {
  int n = 0;
  for (const auto& s : p.segments()) n = std::max(n, static_cast<int>(s.coeffs.cols()));
  return n;
}

/// Appends the coefficients of `p` segment-major, then dimension, then power (padded to n).
void appendCoeffs(const PiecewisePolynomial& p, int n, std::vector<double>* out) {
  for (const auto& s : p.segments())
    for (int d = 0; d < s.coeffs.rows(); ++d)
      for (int k = 0; k < n; ++k) out->push_back(k < s.coeffs.cols() ? s.coeffs(d, k) : 0.0);
}

void checkSignal(const PiecewisePolynomial& p, int dim, const PiecewisePolynomial& ref, const char* name) {
  if (p.numSegments() != ref.numSegments() || p.dimension() != dim) {
    std::ostringstream why;
    why << "toMsg: " << name << " has " << p.numSegments() << " segments of dimension " << p.dimension()
        << ", expected " << ref.numSegments() << " of dimension " << dim;
    throw std::invalid_argument(why.str());
  }
  for (int i = 0; i < p.numSegments(); ++i)
    if (std::abs(p.segments()[i].duration - ref.segments()[i].duration) > 1e-12)
      throw std::invalid_argument(std::string("toMsg: segment durations of ") + name + " differ from position's");
}

/// Reads one signal of `dim` dimensions; false with reason on a size mismatch.
bool readSignal(const std::vector<double>& durations, const std::vector<double>& coeffs, int degree, int dim,
                const char* name, PiecewisePolynomial* out, std::string* why) {
  const std::size_t n = static_cast<std::size_t>(degree) + 1;
  const std::size_t expected = durations.size() * static_cast<std::size_t>(dim) * n;
  if (coeffs.size() != expected) {
    std::ostringstream s;
    s << name << "_coeffs has " << coeffs.size() << " values, expected " << expected << " (" << durations.size()
      << " segments x " << dim << " x (" << name << "_degree " << degree << " + 1))";
    *why = s.str();
    return false;
  }
  std::vector<PolynomialSegment> segs(durations.size());
  for (std::size_t i = 0; i < durations.size(); ++i) {
    segs[i].duration = durations[i];
    segs[i].coeffs.resize(dim, static_cast<Eigen::Index>(n));
    for (int d = 0; d < dim; ++d)
      for (std::size_t k = 0; k < n; ++k) {
        const double c = coeffs[(i * dim + d) * n + k];
        if (!std::isfinite(c)) {
          std::ostringstream s;
          s << name << "_coeffs of segment " << i << " are not finite";
          *why = s.str();
          return false;
        }
        segs[i].coeffs(d, static_cast<Eigen::Index>(k)) = c;
      }
  }
  *out = PiecewisePolynomial(std::move(segs));
  return true;
}

}  // namespace

am_msgs::CoupledTrajectory toMsg(const CoupledTrajectory& traj, const TrajectoryMsgInfo& info) {
  if (traj.empty()) throw std::invalid_argument("toMsg: empty trajectory");
  checkSignal(traj.position, 3, traj.position, "position");
  checkSignal(traj.yaw, 1, traj.position, "yaw");
  // One joint signal per named joint (the arm's N; any 1..kMaxJoints without names).
  const int joints = info.joint_names.empty() ? traj.joints.dimension() : static_cast<int>(info.joint_names.size());
  if (joints < 1 || joints > kMaxJoints) throw std::invalid_argument("toMsg: " + std::to_string(joints) + " joints");
  checkSignal(traj.joints, joints, traj.position, "joints");
  am_msgs::CoupledTrajectory msg;
  msg.header.frame_id = info.frame_id;
  msg.header.stamp = info.start;
  msg.plan_id = info.plan_id;
  msg.goal_id = info.goal_id;
  msg.joint_names = info.joint_names;
  for (const auto& s : traj.position.segments()) msg.durations.push_back(s.duration);
  const int np = maxCoeffCount(traj.position), ny = maxCoeffCount(traj.yaw), nj = maxCoeffCount(traj.joints);
  if (np < 1 || ny < 1 || nj < 1 || np > 256 || ny > 256 || nj > 256)
    throw std::invalid_argument("toMsg: polynomial degree out of range [0, 255]");
  msg.position_degree = static_cast<uint8_t>(np - 1);
  msg.yaw_degree = static_cast<uint8_t>(ny - 1);
  msg.joint_degree = static_cast<uint8_t>(nj - 1);
  appendCoeffs(traj.position, np, &msg.position_coeffs);
  appendCoeffs(traj.yaw, ny, &msg.yaw_coeffs);
  appendCoeffs(traj.joints, nj, &msg.joint_coeffs);
  return msg;
}

bool fromMsg(const am_msgs::CoupledTrajectory& msg, CoupledTrajectory* traj, std::string* why) {
  std::string local;
  std::string& reason = why ? *why : local;
  if (msg.durations.empty()) {
    reason = "trajectory has no segments";
    return false;
  }
  for (std::size_t i = 0; i < msg.durations.size(); ++i)
    if (!(std::isfinite(msg.durations[i]) && msg.durations[i] > 0.0)) {
      std::ostringstream s;
      s << "durations[" << i << "] = " << msg.durations[i] << " must be finite and > 0";
      reason = s.str();
      return false;
    }
  // The number of joints: joint_names' when given, else what the coefficients hold.
  const std::size_t per_joint = msg.durations.size() * (static_cast<std::size_t>(msg.joint_degree) + 1);
  const std::size_t joints = !msg.joint_names.empty() ? msg.joint_names.size() : msg.joint_coeffs.size() / per_joint;
  if (joints < 1 || joints > static_cast<std::size_t>(kMaxJoints)) {
    reason = "the trajectory has " + std::to_string(joints) + " joints; 1 to " + std::to_string(kMaxJoints) + " are taken";
    return false;
  }
  CoupledTrajectory out;
  if (!readSignal(msg.durations, msg.position_coeffs, msg.position_degree, 3, "position", &out.position, &reason) ||
      !readSignal(msg.durations, msg.yaw_coeffs, msg.yaw_degree, 1, "yaw", &out.yaw, &reason) ||
      !readSignal(msg.durations, msg.joint_coeffs, msg.joint_degree, static_cast<int>(joints), "joint", &out.joints,
                  &reason))
    return false;
  *traj = std::move(out);
  reason.clear();
  return true;
}

TrajectoryMsgInfo infoFromMsg(const am_msgs::CoupledTrajectory& msg) {
  TrajectoryMsgInfo info;
  info.frame_id = msg.header.frame_id;
  info.start = msg.header.stamp;
  info.plan_id = msg.plan_id;
  info.joint_names = msg.joint_names;
  return info;
}

}  // namespace am_planning::ros_conv
