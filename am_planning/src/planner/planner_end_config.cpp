// Planner stage 2: the end configuration. For the pitch-pitch arm: candidate (yaw, theta1, theta2)
// hovering poses that put the end effector on the goal with the requested direction (closed-form
// arm IK), scored by the time the yaw and joint moves need at their rate limits, checked against
// the map (endPoseFree), and the affine map of the free end parameters that the NLP optimises.
// Any other arm: planner_end_search.cpp.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "planner_internal.h"

namespace am_planning::detail {

std::vector<Eigen::Vector3d> hullProbePoints(const RobotConfig& robot, const Eigen::Vector3d& x, const Eigen::Matrix3d& R,
                                             const JointVector& theta, double spacing) {
  const std::vector<Eigen::Vector3d> vb = robotHullVerticesBody(robot, theta);
  std::vector<Eigen::Vector3d> w;
  for (const auto& v : vb) w.push_back(x + R * v);
  const size_t nv = w.size();
  for (size_t i = 0; i < nv; ++i)
    for (size_t j = i + 1; j < nv; ++j) {
      const int k = static_cast<int>(std::ceil((w[i] - w[j]).norm() / spacing));
      for (int m = 1; m < k; ++m) w.push_back(w[i] + (w[j] - w[i]) * (static_cast<double>(m) / k));
    }
  return w;
}

std::vector<Eigen::Vector3d> PlanRun::goalKeepPoints(const Eigen::Vector3d& body, double yaw,
                                                     const JointVector& theta) const {
  const Eigen::Matrix3d R = rotZ(yaw);
  std::vector<Eigen::Vector3d> keep;
  for (const auto& v : robotHullVerticesBody(robot_, theta)) keep.push_back(body + R * v);
  keep.push_back(req_.goal.position);
  return keep;
}

bool PlanRun::endPoseFree(double yaw, const JointVector& th, double clearance, Eigen::Vector3d* body,
                          std::string* why) const {
  if (!endPoseClear(yaw, th, clearance, body, why)) return false;
  // Free is not enough: the corridor's last polyhedron must hold the end hull, and its
  // decomposition cannot cut off a voxel that comes closer to the hull's faces than a cell
  // (the clearance above is measured at the vertices). The same test the decomposition
  // makes, with the builder it tries first (the surface grid is the same for every one).
  const auto builder = builders_->get(cfg_.corridor.inflation_radius);
  const std::string held = builder->holdsAround(map_, *body, goalKeepPoints(*body, yaw, th));
  if (held.empty()) return true;
  if (why) *why = "the corridor cannot hold the robot hull at " + vecStr(*body) + ": " + held;
  return false;
}

bool PlanRun::endPoseClear(double yaw, const JointVector& th, double clearance, Eigen::Vector3d* body,
                           std::string* why) const {
  const Eigen::Matrix3d R = rotZ(yaw);
  const Eigen::Vector3d pee = armForwardKinematics(robot_, th).endEffector();
  const Eigen::Vector3d x = req_.goal.position - R * pee;
  *body = x;
  const double reach = cfg_.envelope == Envelope::kSphere ? cfg_.sphere_radius : 0.35;
  for (int d = 0; d < 3; ++d)
    if (x(d) - reach < map_.boundsMin()(d) || x(d) + reach > map_.boundsMax()(d)) {
      if (why) *why = "the robot at " + vecStr(x) + " would leave the map bounds";
      return false;
    }
  const double res = map_.resolution();
  if (cfg_.envelope == Envelope::kSphere) {
    const double dist = obstacleDistance(map_, x, cfg_.sphere_radius + 1.0);
    if (dist >= cfg_.sphere_radius + cfg_.safety_margin + res) return true;
    if (why) {
      std::ostringstream w;
      w.precision(3);
      w << "the sphere envelope at " << vecStr(x) << " has " << dist << " m to the nearest obstacle, it needs "
        << cfg_.sphere_radius + cfg_.safety_margin + res << " m";
      *why = w.str();
    }
    return false;
  }
  // The hull must be free with room to spare: the last corridor polyhedron must hold it.
  Eigen::Vector3d hit;
  if (hullMeetsObstacle(map_, robot_, x, R, th, &hit)) {
    if (why) *why = "the robot hull at " + vecStr(x) + " meets an obstacle near " + vecStr(hit);
    return false;
  }
  // Clearance for the corridor decomposition around the goal; the end effector itself sits
  // on the goal point (already checked free), which may be right at an obstacle surface.
  const std::vector<Eigen::Vector3d> vb = robotHullVerticesBody(robot_, th);
  for (size_t k = 0; k + 1 < vb.size(); ++k) {
    const double dist = obstacleDistance(map_, x + R * vb[k], 1.0);
    if (dist < cfg_.safety_margin + clearance) {
      if (why) {
        std::ostringstream w;
        w.precision(3);
        w << "the robot hull at " << vecStr(x) << " has a vertex " << dist << " m from an obstacle (needs "
          << cfg_.safety_margin + clearance << " m)";
        *why = w.str();
      }
      return false;
    }
  }
  return true;
}

/// One chooseEnd() call: the approach directions that meet the direction goal, the candidate
/// end poses on them, the cheapest free one, and the affine map of its free parameters;
/// choose() runs the steps in order.
class PlanRun::EndChooser {
 public:
  explicit EndChooser(const PlanRun& run);
  EndChoice choose();

 private:
  /// A candidate (yaw, theta12) pair that meets the direction goal; theta1 is gridded later.
  struct Dir {
    double yaw;
    double t12;
    bool yaw_free, t12_free;
  };
  /// dirs_ for the goal's direction mode; false (and out_'s failure set) when there is none.
  bool directions();
  bool fixedDirections();
  bool rangeDirections();
  void candidates();
  /// The multirotor position at an end pose (yaw, joints th) with the end effector on the goal.
  Eigen::Vector3d bodyAt(double yaw, const JointVector& th) const;
  /// Whether `x` lies strictly inside the map bounds.
  bool inMap(const Eigen::Vector3d& x) const;
  bool zeroMoveFree() const;
  void gridCandidates();
  /// The cheapest candidate that is free (body_ gets its multirotor position); null (and
  /// out_'s failure set) when none is.
  const EndCandidate* firstFree();
  /// out_.map and out_.p0: the affine map of [yaw, theta1, theta2] by the free parameters.
  void finalMap(const EndCandidate& best);

  const PlanRun& run_;
  const EeGoal& g_;
  const StartState& s_;
  const JointVector jmin_, jmax_;
  const double t12_min_, t12_max_;
  std::vector<Dir> dirs_;
  std::vector<EndCandidate> cands_;
  Eigen::Vector3d body_;
  EndChoice out_;
};

PlanRun::EndChooser::EndChooser(const PlanRun& run)
    : run_(run),
      g_(run.req_.goal),
      s_(run.req_.start),
      jmin_(run.robot_.jointMin()),
      jmax_(run.robot_.jointMax()),
      t12_min_(jmin_.sum()),
      t12_max_(jmax_.sum()) {}

EndChoice PlanRun::EndChooser::choose() {
  if (!directions()) return out_;
  candidates();
  const EndCandidate* best = firstFree();
  if (!best) return out_;
  out_.body_goal = body_;
  out_.yaw = best->yaw;
  out_.theta = jointVector({best->theta1, best->theta2});
  finalMap(*best);
  return out_;
}

bool PlanRun::EndChooser::directions() {
  if (g_.mode == DirectionMode::kNone) {
    for (int k = -12; k <= 12; ++k) dirs_.push_back({s_.yaw + 0.25 * k, 0.0, true, true});
    return true;
  }
  if (g_.mode == DirectionMode::kFixed) return fixedDirections();
  return rangeDirections();
}

bool PlanRun::EndChooser::fixedDirections() {
  auto nearYaw = [&](double yaw) { return s_.yaw + wrapToPi(yaw - s_.yaw); };
  const Eigen::Vector3d a = g_.direction.normalized();
  const double h = std::hypot(a.x(), a.y());
  const double t12a = std::atan2(-a.z(), h);  // branch cos(t12) >= 0
  const double t12b = M_PI - t12a;            // branch cos(t12) <= 0, heading flipped
  for (int br = 0; br < 2; ++br) {
    double t12 = br == 0 ? t12a : t12b;
    // Bring t12 into the reachable interval if a 2 pi shift does it.
    for (double sh : {0.0, 2 * M_PI, -2 * M_PI})
      if (t12 + sh >= t12_min_ && t12 + sh <= t12_max_) {
        t12 += sh;
        break;
      }
    if (t12 < t12_min_ || t12 > t12_max_) continue;
    if (h < 1e-6) {
      for (int k = -12; k <= 12; ++k) dirs_.push_back({s_.yaw + 0.25 * k, t12, true, false});
    } else {
      const double yaw = br == 0 ? std::atan2(a.y(), a.x()) : std::atan2(-a.y(), -a.x());
      dirs_.push_back({nearYaw(yaw), t12, false, false});
    }
  }
  if (!dirs_.empty()) return true;
  out_.status = PlanStatus::kGoalOutOfWorkspace;
  out_.reason = "goal direction " + vecStr(a) + " needs theta1+theta2 outside the joint limits [" +
                std::to_string(t12_min_) + ", " + std::to_string(t12_max_) + "] rad";
  return false;
}

bool PlanRun::EndChooser::rangeDirections() {
  const bool t12_fixed = g_.direction_max.z() - g_.direction_min.z() < 1e-6;
  // Keep directions inside the range with a margin of a fifth of each width, except at a
  // bound of -1 or 1: a unit vector cannot pass it, and a margin there would exclude the
  // axis itself (a range "within 0.8 of +x" would never approach along +x, the one
  // direction a narrow recess may leave room for). Gridded from the start yaw and joints
  // (on the grid) in 0.01 rad of yaw and 0.02 rad of theta1+theta2, coarser (x2, x4, ...)
  // while that gives more than kMaxDirs directions: bounded work when no end pose is free.
  constexpr size_t kMaxDirs = 300;
  auto inRange = [&](const Eigen::Vector3d& a) {
    for (int c = 0; c < 3; ++c) {
      const double m = 0.2 * (g_.direction_max(c) - g_.direction_min(c));
      const double m_lo = g_.direction_min(c) <= -1.0 + 1e-9 ? 0.0 : m;
      const double m_hi = g_.direction_max(c) >= 1.0 - 1e-9 ? 0.0 : m;
      if (a(c) < g_.direction_min(c) + m_lo - 1e-9 || a(c) > g_.direction_max(c) - m_hi + 1e-9) return false;
    }
    return true;
  };
  for (double k = 1.0; dirs_.empty() || (dirs_.size() > kMaxDirs && k <= 16.0); k *= 2.0) {
    dirs_.clear();
    std::vector<double> t12s;
    if (t12_fixed) {
      const double az = std::clamp(0.5 * (g_.direction_min.z() + g_.direction_max.z()), -1.0, 1.0);
      for (double t : {std::asin(-az), M_PI - std::asin(-az)})
        if (t >= t12_min_ && t <= t12_max_) t12s.push_back(t);
    } else {
      const double t0 = std::clamp(s_.joints.sum(), t12_min_, t12_max_);  // the start's, on the grid
      for (double t = t0; t <= t12_max_ + 1e-9; t += 0.02 * k) t12s.push_back(t);
      for (double t = t0 - 0.02 * k; t >= t12_min_ - 1e-9; t -= 0.02 * k) t12s.push_back(t);
    }
    const int n = static_cast<int>(std::floor(M_PI / (0.01 * k)));
    for (double t12 : t12s)
      for (int i = -n; i <= n; ++i) {
        const double yaw = s_.yaw + 0.01 * k * i;
        const Eigen::Vector3d a(std::cos(yaw) * std::cos(t12), std::sin(yaw) * std::cos(t12), -std::sin(t12));
        if (inRange(a)) dirs_.push_back({yaw, t12, true, !t12_fixed});
      }
    if (dirs_.empty()) break;
  }
  if (!dirs_.empty()) return true;
  out_.status = PlanStatus::kGoalOutOfWorkspace;
  out_.reason = "no reachable approach direction lies inside the goal direction range";
  return false;
}

Eigen::Vector3d PlanRun::EndChooser::bodyAt(double yaw, const JointVector& th) const {
  return g_.position - rotZ(yaw) * armForwardKinematics(run_.robot_, th).endEffector();
}

bool PlanRun::EndChooser::inMap(const Eigen::Vector3d& x) const {
  bool inb = true;
  for (int d = 0; d < 3; ++d) inb = inb && x(d) > run_.map_.boundsMin()(d) && x(d) < run_.map_.boundsMax()(d);
  return inb;
}

void PlanRun::EndChooser::candidates() {
  // Without a direction goal the zero-move candidate (start yaw and joints, score 0) is the
  // one tried first; when it is in the map and free at the first pass's clearance it is the
  // choice, so the ~20k others need not be generated (about a millisecond).
  if (g_.mode == DirectionMode::kNone && zeroMoveFree()) {
    cands_.push_back({s_.yaw, s_.joints(0), s_.joints(1), 0.0, 0.0});
    return;
  }
  gridCandidates();
}

bool PlanRun::EndChooser::zeroMoveFree() const {
  Eigen::Vector3d body0;
  return inMap(bodyAt(s_.yaw, s_.joints)) && run_.endPoseFree(s_.yaw, s_.joints, 0.1, &body0);
}

void PlanRun::EndChooser::gridCandidates() {
  // Score by the time the yaw and joint moves need at their rate limits (the scarce resource).
  const double step = 0.1;
  const DynamicLimits& lim = run_.cfg_.limits;
  for (const Dir& d : dirs_) {
    std::vector<double> t1s = {s_.joints(0)};
    for (double t1 = jmin_(0); t1 <= jmax_(0) + 1e-9; t1 += step) t1s.push_back(t1);
    for (double t1 : t1s) {
      std::vector<double> t2s;
      if (g_.mode == DirectionMode::kNone) {
        t2s.push_back(s_.joints(1));
        for (double t2 = jmin_(1); t2 <= jmax_(1) + 1e-9; t2 += step) t2s.push_back(t2);
      } else {
        t2s.push_back(d.t12 - t1);
      }
      for (double t2 : t2s) {
        if (t1 < jmin_(0) || t1 > jmax_(0) || t2 < jmin_(1) || t2 > jmax_(1)) continue;
        const double my = std::abs(d.yaw - s_.yaw) / lim.yaw_rate_max;
        const double m1 = std::abs(t1 - s_.joints(0)) / lim.joint_rate_max(0);
        const double m2 = std::abs(t2 - s_.joints(1)) / lim.joint_rate_max(1);
        cands_.push_back({d.yaw, t1, t2, std::max({my, m1, m2}), my + m1 + m2});
      }
    }
  }
}

const EndCandidate* PlanRun::EndChooser::firstFree() {
  // Usually the cheapest candidate is free: put it first in O(n) and sort the rest only if
  // it is not (sorting ~20k candidates costs about a millisecond).
  const auto by_score = [](const EndCandidate& a, const EndCandidate& b) {
    return a.score < b.score || (a.score == b.score && a.tie < b.tie);
  };
  if (!cands_.empty()) std::iter_swap(cands_.begin(), std::min_element(cands_.begin(), cands_.end(), by_score));
  bool sorted = false;
  bool any_in_bounds = false;
  std::string first_why;  // why the cheapest in-map candidate is not free (for the reason)
  int tested_total = 0;
  // First pass wants 0.1 m around the hull (room for the goal polyhedron); the second accepts
  // 0.02 m. Bounded work: the ordering puts the cheap moves first.
  for (double clearance : {0.1, 0.02}) {
    int tested = 0;
    for (size_t ci = 0; ci < cands_.size(); ++ci) {
      if (ci == 1 && !sorted) {
        std::sort(cands_.begin() + 1, cands_.end(), by_score);
        sorted = true;
      }
      const EndCandidate& c = cands_[ci];
      if (run_.remaining() <= 0.0) {
        out_.status = PlanStatus::kTimeLimit;
        out_.reason = "time limit of " + std::to_string(run_.cfg_.max_solve_time_s) + " s reached choosing the end pose";
        return nullptr;
      }
      if (++tested > 20000) break;
      const bool inb = inMap(bodyAt(c.yaw, jointVector({c.theta1, c.theta2})));
      any_in_bounds = any_in_bounds || inb;
      if (!inb) continue;
      ++tested_total;
      if (run_.endPoseFree(c.yaw, jointVector({c.theta1, c.theta2}), clearance, &body_, first_why.empty() ? &first_why : nullptr))
        return &c;
    }
  }
  out_.status = any_in_bounds ? PlanStatus::kGoalInCollision : PlanStatus::kGoalOutOfWorkspace;
  out_.reason = any_in_bounds ? "no collision-free robot pose reaches the end-effector goal " + vecStr(g_.position) +
                                    (g_.mode == DirectionMode::kNone ? "" : " with the requested direction") + " (" +
                                    std::to_string(tested_total) + " end poses tried; the cheapest: " + first_why + ")"
                              : "the end-effector goal " + vecStr(g_.position) + " needs the multirotor outside the map";
  return nullptr;
}

void PlanRun::EndChooser::finalMap(const EndCandidate& best) {
  // Affine parametrisation of [yaw, theta1, theta2] by the free parameters p.
  FinalConfigMap& fm = out_.map;
  std::vector<Eigen::Vector3d> cols;
  std::vector<double> lo, hi, p0;
  const double inf = HUGE_VAL;
  const Dir* dsel = nullptr;
  for (const Dir& d : dirs_)
    if (std::abs(d.yaw - best.yaw) < 1e-12 && (g_.mode == DirectionMode::kNone || std::abs(d.t12 - best.theta1 - best.theta2) < 1e-9)) {
      dsel = &d;
      break;
    }
  const bool yaw_free = g_.mode == DirectionMode::kNone || (dsel && dsel->yaw_free);
  fm.offset.setZero(3);
  if (yaw_free) {
    cols.push_back(Eigen::Vector3d::UnitX());
    lo.push_back(-inf);
    hi.push_back(inf);
    p0.push_back(best.yaw);
  } else {
    fm.offset(0) = best.yaw;
  }
  if (g_.mode == DirectionMode::kNone) {
    cols.push_back(Eigen::Vector3d::UnitY());
    cols.push_back(Eigen::Vector3d::UnitZ());
    lo.insert(lo.end(), {jmin_(0), jmin_(1)});
    hi.insert(hi.end(), {jmax_(0), jmax_(1)});
    p0.insert(p0.end(), {best.theta1, best.theta2});
  } else {
    const double t12 = best.theta1 + best.theta2;
    const bool t12_free = dsel && dsel->t12_free;
    // theta1 free, theta2 = t12 - theta1.
    cols.push_back(Eigen::Vector3d(0, 1, -1));
    if (t12_free) {
      cols.push_back(Eigen::Vector3d(0, 0, 1));
      lo.push_back(jmin_(0));
      hi.push_back(jmax_(0));
      lo.push_back(t12_min_);
      hi.push_back(t12_max_);
      p0.push_back(best.theta1);
      p0.push_back(t12);
    } else {
      fm.offset(2) = t12;
      lo.push_back(std::max(jmin_(0), t12 - jmax_(1)));
      hi.push_back(std::min(jmax_(0), t12 - jmin_(1)));
      p0.push_back(best.theta1);
    }
  }
  fm.J.resize(3, static_cast<int>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) fm.J.col(static_cast<int>(k)) = cols[k];
  fm.p_lower = Eigen::Map<Eigen::VectorXd>(lo.data(), static_cast<int>(lo.size()));
  fm.p_upper = Eigen::Map<Eigen::VectorXd>(hi.data(), static_cast<int>(hi.size()));
  out_.p0 = Eigen::Map<Eigen::VectorXd>(p0.data(), static_cast<int>(p0.size()));
}

EndChoice PlanRun::chooseEnd() const {
  // The pitch-pitch arm has a closed form; any other chain is searched (planner_end_search.cpp).
  if (asPitchPitch(robot_.arm)) return EndChooser(*this).choose();
  return searchEnd();
}

}  // namespace am_planning::detail
