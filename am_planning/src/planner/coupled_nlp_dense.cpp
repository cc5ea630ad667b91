// CoupledNlp::denseCheck: the continuous trajectory checked every dt against the corridor and
// the limits. With DenseSampling::kBounded (the default) the samples are visited in groups: one
// sample in the middle of each group, with a bound on how fast every checked quantity can change
// around it, proves for most groups that none of their samples can lower the minimum clearance
// or raise the largest violation, and only the other groups are sampled in full. The result is
// the one of visiting every sample (DenseSampling::kEverySample; a gtest compares the two).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "am_planning/planner/coupled_nlp.h"
#include "am_planning/trajectory/motion_bound.h"

namespace am_planning {

namespace {

// Lean value-only evaluation (Horner, no allocation in the loop): this runs at 1 ms.
double horner(const double* c, int nc, double tau, int k) { return PolynomialView{c, nc, 1}.derivative(tau, k); }

/// The flat outputs and their rates at one instant of denseCheck.
struct FlatSample {
  Eigen::Vector3d x, v, a;
  double yaw, yawd;
  JointVector th, thd;
};

/// The coefficients of one segment of the three splines.
struct SegmentCoeffs {
  SegmentCoeffs(const MincoSpline& pos, const MincoSpline& yaw, const MincoSpline& joint, int i)
      : Np(pos.numCoeffs()), Ny(yaw.numCoeffs()), Nj(joint.numCoeffs()),
        cp(pos.coeffs().middleRows(Np * i, Np)),  // column-major: column d is contiguous
        cy(yaw.coeffs().middleRows(Ny * i, Ny)),
        cj(joint.coeffs().middleRows(Nj * i, Nj)) {}
  FlatSample at(double tau) const {
    FlatSample s;
    for (int d = 0; d < 3; ++d) {
      s.x(d) = horner(cp.col(d).data(), Np, tau, 0);
      s.v(d) = horner(cp.col(d).data(), Np, tau, 1);
      s.a(d) = horner(cp.col(d).data(), Np, tau, 2);
    }
    s.yaw = horner(cy.data(), Ny, tau, 0);
    s.yawd = horner(cy.data(), Ny, tau, 1);
    const int nj = static_cast<int>(cj.cols());
    s.th.resize(nj);
    s.thd.resize(nj);
    for (int d = 0; d < nj; ++d) {
      s.th(d) = horner(cj.col(d).data(), Nj, tau, 0);
      s.thd(d) = horner(cj.col(d).data(), Nj, tau, 1);
    }
    return s;
  }
  Eigen::Vector3d positionAt(double tau) const {
    return {horner(cp.col(0).data(), Np, tau, 0), horner(cp.col(1).data(), Np, tau, 0),
            horner(cp.col(2).data(), Np, tau, 0)};
  }
  SegmentPolynomials polynomials() const {
    SegmentPolynomials p;
    for (int d = 0; d < 3; ++d) p.position[d] = {cp.col(d).data(), Np, 1};
    p.yaw = {cy.data(), Ny, 1};
    p.num_joints = static_cast<int>(cj.cols());
    for (int d = 0; d < p.num_joints; ++d) p.joints[d] = {cj.col(d).data(), Nj, 1};
    return p;
  }
  const int Np, Ny, Nj;
  const Eigen::MatrixXd cp, cy, cj;
};

/// What a group of samples can at most do, from its middle sample: the smallest clearance
/// (m) and the largest normalised violation any instant of the group can have.
struct GroupBound {
  double slack_lower{-std::numeric_limits<double>::infinity()};
  double violation_upper{std::numeric_limits<double>::infinity()};
};

/// denseCheck's pass over the segments: the running result and the reused buffers.
class DenseChecker {
 public:
  /// A segment's worst violating sample (value > 0) so far; frac < 0 while there is none.
  struct SegmentWorst {
    double value{0.0};
    double frac{-1.0};
  };

  DenseChecker(const NlpSetup& setup, DenseCheck* out)
      : setup_(setup), cf_(setup.config), out_(*out), verts_(setup.robot.body_vertices.size() + setup.robot.dof() + 1),
        joint_min_(setup.robot.jointMin()), joint_max_(setup.robot.jointMax()), prev_(setup.start.position) {
    // Every hull vertex lies within r_hull of the CoM, whatever the attitude and joints: a face
    // farther than r_hull + (the smallest slack so far, or the margin) from the CoM cannot lower
    // the minimum nor be violated, so its vertex loop is skipped (and the attitude and arm
    // kinematics too when every face is that far). The result is the same as the full loop.
    r_hull_ = hullRadius(setup_.robot);
    arm_reach_ = armReach(setup_.robot);
  }

  /// Samples segment i (duration Ti) at `steps` + 1 instants, ends included.
  void checkSegment(int i, double Ti, int steps, const SegmentCoeffs& c) {
    SegmentWorst worst;
    for (int k = 0; k <= steps; ++k) {
      const double frac = static_cast<double>(k) / steps;
      visit(i, frac, frac * Ti, c, &worst);
      addPathPoint(c.positionAt(frac * Ti));
    }
    if (worst.frac >= 0.0) out_.worst.push_back({i, worst.frac});
  }

  /// kBounded, first pass: the middle sample of every group of segment i, with its bound.
  void checkGroupMiddles(int i, double Ti, int steps, int group, const SegmentCoeffs& c, SegmentWorst* worst,
                         std::vector<GroupBound>* bounds) {
    const double dt = Ti / steps;
    for (int k0 = 0; k0 < steps; k0 += group) {
      const int k1 = std::min(k0 + group, steps), km = (k0 + k1) / 2;
      const double frac = static_cast<double>(km) / steps;
      const double slack = visit(i, frac, frac * Ti, c, worst);
      bounds->push_back(groupBound(c, frac * Ti, std::max(km - k0, k1 - km) * dt, slack));
    }
  }

  /// kBounded, second pass: every sample of the groups whose bound does not rule them out.
  void checkUnboundedGroups(int i, double Ti, int steps, int group, const SegmentCoeffs& c, SegmentWorst* worst,
                            const std::vector<GroupBound>& bounds) {
    std::vector<char> skip(bounds.size());
    for (size_t g = 0; g < bounds.size(); ++g) {
      const GroupBound& b = bounds[g];
      // Ruled out when no instant can lower the minimum, raise the maximum or the segment's worst.
      skip[g] = b.slack_lower >= out_.min_clearance && b.violation_upper <= out_.max_violation &&
                b.violation_upper <= std::max(worst->value, 0.0);
    }
    const int groups = static_cast<int>(bounds.size());
    for (int k = 0; k <= steps; ++k) {
      const double frac = static_cast<double>(k) / steps;
      // Group g spans samples g * group .. (g + 1) * group: a group's first sample is the
      // previous group's last.
      const int g = k / group;
      const bool covered = (g < groups && skip[g]) || (k % group == 0 && g > 0 && skip[g - 1]);
      if (!covered) visit(i, frac, frac * Ti, c, worst);
      addPathPoint(c.positionAt(frac * Ti));
    }
    if (worst->frac >= 0.0) out_.worst.push_back({i, worst->frac});
  }

 private:
  /// One sample: updates the result and the segment's worst; returns the slack (m).
  double visit(int i, double frac, double tau, const SegmentCoeffs& c, SegmentWorst* worst) {
    const FlatSample s = c.at(tau);
    ++out_.samples;
    const am_mapping::Polyhedron& poly = setup_.polyhedra[i];
    const double slack =
        cf_.envelope == Envelope::kPolyhedron ? polyhedronSlack(poly, s) : sphereSlack(poly, s.x);
    out_.min_clearance = std::min(out_.min_clearance, slack);
    const double viol = violation(s, slack);
    out_.max_violation = std::max(out_.max_violation, viol);
    if (viol > worst->value) {
      worst->value = viol;
      worst->frac = frac;
    }
    return slack;
  }

  void addPathPoint(const Eigen::Vector3d& x) {
    out_.path_length += (x - prev_).norm();
    prev_ = x;
  }

  /// The bound of a group: every instant within hw (s) of tau, where the hull's slack is
  /// `slack` (each vertex-face distance changes no faster than the vertex moves).
  GroupBound groupBound(const SegmentCoeffs& c, double tau, double hw, double slack) const {
    GroupBound b;
    const MotionBound m = boundMotion(c.polynomials(), tau, hw, r_hull_, arm_reach_);
    const bool poly_env = cf_.envelope == Envelope::kPolyhedron;
    if (poly_env && !m.bounded) return b;  // no attitude-rate bound near free fall: sample in full
    const DynamicLimits& L = cf_.limits;
    double limit_violation = m.yaw_rate_max / L.yaw_rate_max - 1.0;
    for (int d = 0; d < 3; ++d)
      limit_violation = std::max({limit_violation, m.speed_max(d) / L.v_max(d) - 1.0, m.accel_max(d) / L.a_max(d) - 1.0});
    for (int d = 0; d < joint_min_.size(); ++d)
      limit_violation = std::max({limit_violation, m.joint_rate_max(d) / L.joint_rate_max(d) - 1.0,
                                  5e3 * (m.joint_high(d) - joint_max_(d)), 5e3 * (joint_min_(d) - m.joint_low(d))});
    b.slack_lower = slack - (poly_env ? m.hull_speed : m.com_speed) * hw;
    b.violation_upper = std::max(cf_.safety_margin - b.slack_lower, limit_violation);
    return b;
  }

  /// Smallest distance of the hull to a face (m).
  double polyhedronSlack(const am_mapping::Polyhedron& poly, const FlatSample& s) {
    const Eigen::Vector3d& x = s.x;
    const int nf = poly.numFaces();
    double slack = 1e9;
    const double skip_above = r_hull_ + std::max(out_.min_clearance, cf_.safety_margin) + 1e-9;
    face_dist_.resize(static_cast<size_t>(nf));
    bool any_near = false;
    for (int f = 0; f < nf; ++f) {
      face_dist_[f] = poly.b(f) - (poly.A(f, 0) * x.x() + poly.A(f, 1) * x.y() + poly.A(f, 2) * x.z());
      if (face_dist_[f] < skip_above) any_near = true;
      else slack = std::min(slack, face_dist_[f] - r_hull_);  // a lower bound, >= the threshold
    }
    if (!any_near) return slack;
    const Eigen::Matrix3d R = attitudeFromFlatOutputs(s.a, s.yaw);
    setup_.robot.arm.evaluate(s.th, false, &arm_);
    size_t nv = 0;
    for (const auto& bv : setup_.robot.body_vertices) verts_[nv++] = x + R * bv;
    for (const auto& p : arm_.points) verts_[nv++] = x + R * p;
    // Plain loops: a dynamic-size Eigen temporary here would allocate per vertex and sample.
    for (int f = 0; f < nf; ++f) {
      if (face_dist_[f] >= skip_above) continue;
      for (const auto& w : verts_)
        slack = std::min(slack, poly.b(f) - (poly.A(f, 0) * w.x() + poly.A(f, 1) * w.y() + poly.A(f, 2) * w.z()));
    }
    return slack;
  }

  /// Smallest distance of the sphere to a face (m).
  double sphereSlack(const am_mapping::Polyhedron& poly, const Eigen::Vector3d& x) const {
    double slack = 1e9;
    const int nf = poly.numFaces();
    for (int f = 0; f < nf; ++f)
      slack = std::min(slack, poly.b(f) - (poly.A(f, 0) * x.x() + poly.A(f, 1) * x.y() + poly.A(f, 2) * x.z()));
    slack -= cf_.sphere_radius;
    return slack;
  }

  /// The largest normalised violation at one sample (hull m, limits fraction of limit).
  double violation(const FlatSample& s, double slack) const {
    const DynamicLimits& L = cf_.limits;
    double viol = cf_.safety_margin - slack;
    for (int d = 0; d < 3; ++d) {
      viol = std::max(viol, std::abs(s.v(d)) / L.v_max(d) - 1.0);
      viol = std::max(viol, std::abs(s.a(d)) / L.a_max(d) - 1.0);
    }
    viol = std::max(viol, std::abs(s.yawd) / L.yaw_rate_max - 1.0);
    for (int d = 0; d < s.th.size(); ++d) {
      viol = std::max(viol, std::abs(s.thd(d)) / L.joint_rate_max(d) - 1.0);
      // Joint limits are hard (no 1 % tolerance): scale so 1e-6 rad counts as 5e-3.
      viol = std::max({viol, 5e3 * (s.th(d) - joint_max_(d)), 5e3 * (joint_min_(d) - s.th(d))});
    }
    return viol;
  }

  const NlpSetup& setup_;
  const PlannerConfig& cf_;
  DenseCheck& out_;
  double r_hull_, arm_reach_;
  std::vector<Eigen::Vector3d> verts_;
  const JointVector joint_min_, joint_max_;  ///< rad, the arm's position limits
  ChainPoints arm_;                          ///< the arm's points at a sample (reused)
  std::vector<double> face_dist_;
  Eigen::Vector3d prev_;
};

}  // namespace

DenseCheck CoupledNlp::denseCheck(const Eigen::VectorXd& z, double dt, int segments, DenseSampling sampling) {
  update(z, false);
  DenseCheck out;
  DenseChecker checker(setup_, &out);
  const int checked = segments < 0 ? n_ : std::min(segments, n_);
  const auto steps = [&](int i) { return std::max(1, static_cast<int>(std::ceil(z(idxT(i)) / dt))); };
  if (sampling == DenseSampling::kEverySample) {
    for (int i = 0; i < checked; ++i) checker.checkSegment(i, z(idxT(i)), steps(i), SegmentCoeffs(pos_, yaw_, joint_, i));
    return out;
  }
  // Groups of 16 samples: at 1 ms about 1/16 of the samples plus the groups near the extremes.
  constexpr int kGroup = 16;
  std::vector<std::vector<GroupBound>> bounds(static_cast<size_t>(checked));
  std::vector<DenseChecker::SegmentWorst> worst(static_cast<size_t>(checked));
  std::vector<SegmentCoeffs> coeffs;  // each segment's coefficients, copied once for both passes
  coeffs.reserve(static_cast<size_t>(checked));
  for (int i = 0; i < checked; ++i) coeffs.emplace_back(pos_, yaw_, joint_, i);
  for (int i = 0; i < checked; ++i)
    checker.checkGroupMiddles(i, z(idxT(i)), steps(i), kGroup, coeffs[size_t(i)], &worst[i], &bounds[i]);
  for (int i = 0; i < checked; ++i)
    checker.checkUnboundedGroups(i, z(idxT(i)), steps(i), kGroup, coeffs[size_t(i)], &worst[i], bounds[i]);
  return out;
}

}  // namespace am_planning
