// Analytic gradients of the spline map, the cost and every constraint row against central
// finite differences (the only place finite differences are used).
#include <gtest/gtest.h>

#include <random>

#include "../../src/planner/planner_window.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/planner/coupled_nlp.h"
#include "am_planning/trajectory/minco_spline.h"
#include "am_planning/trajectory/motion_bound.h"

using namespace am_planning;

namespace {

NlpSetup makeSetup(DirectionMode mode, Envelope env, int n) {
  NlpSetup s;
  s.config.envelope = env;
  s.start.position = {0.0, 0.0, 1.0};
  s.start.velocity = {0.2, -0.1, 0.05};
  s.start.acceleration = {0.1, 0.2, -0.1};
  s.start.yaw = 0.3;
  s.start.yaw_rate = 0.02;
  s.start.joints = jointVector({0.6, -0.9});
  s.start.joint_rates = jointVector({0.05, -0.03});
  s.goal.position = {3.0, 1.0, 1.2};
  s.goal.mode = mode;
  s.goal.direction_min = {-0.6, -0.9, -0.1};
  s.goal.direction_max = {-0.4, -0.8, 0.1};
  FinalConfigMap& fm = s.final_map;
  if (mode == DirectionMode::kFixed) {
    fm.offset = Eigen::Vector3d(0.4, 0.0, 0.2);
    fm.J = Eigen::MatrixXd(3, 1);
    fm.J << 0, 1, -1;
  } else {
    fm.J = Eigen::MatrixXd::Identity(3, 3);
    if (mode == DirectionMode::kRange) fm.J(2, 1) = -1.0, fm.J(2, 2) = 1.0;
  }
  fm.p_lower = Eigen::VectorXd::Constant(fm.J.cols(), -10);
  fm.p_upper = Eigen::VectorXd::Constant(fm.J.cols(), 10);
  for (int i = 0; i < n; ++i) {
    am_mapping::Polyhedron p = am_mapping::Polyhedron::fromBox(Eigen::Vector3d(-1.0 + i, -1.5, 0.0),
                                                               Eigen::Vector3d(2.0 + i, 1.5 + 0.2 * i, 2.5));
    p.addHalfSpace(Eigen::Vector3d(1.0, 1.0, 0.3), 4.0 + i);  // a slanted face
    s.polyhedra.push_back(p);
  }
  return s;
}

Eigen::VectorXd randomZ(const CoupledNlp& nlp, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const int n = nlp.numSegments();
  Eigen::VectorXd z(nlp.numVariables());
  for (int i = 0; i < n; ++i) z(nlp.idxT(i)) = 1.5 + u(rng) + 0.4 * i;
  for (int j = 0; j + 1 < n; ++j) {
    for (int d = 0; d < 3; ++d) z(nlp.idxPos(j, d)) = (d == 0 ? 1.0 + j : 0.5) + u(rng);
    z(nlp.idxYaw(j)) = 0.3 + u(rng);
    z(nlp.idxJoint(j, 0)) = 0.8 + u(rng);
    z(nlp.idxJoint(j, 1)) = -0.5 + u(rng);
  }
  const int np = nlp.setup().final_map.numParams();
  for (int m = 0; m < np; ++m) z(nlp.idxParam(m)) = (np == 1 ? 0.7 : (m == 0 ? -2.0 : 0.7)) + u(rng);
  return z;
}

}  // namespace

TEST(MincoSpline, InterpolatesAndIsSmooth) {
  for (int s : {2, 3}) {
    MincoSpline sp(s, 2);
    const int n = 4;
    Eigen::MatrixXd head = Eigen::MatrixXd::Random(s, 2), tail = Eigen::MatrixXd::Random(s, 2);
    Eigen::MatrixXd wp = Eigen::MatrixXd::Random(n - 1, 2);
    Eigen::VectorXd T(n);
    T << 1.0, 0.7, 1.3, 2.0;
    sp.build(head, tail, wp, T, false);
    const PiecewisePolynomial p = sp.toPolynomial();
    for (int k = 0; k < s; ++k) {
      EXPECT_TRUE(p.evaluate(0.0, k).isApprox(head.row(k).transpose(), 1e-9)) << "s " << s << " k " << k;
      // At T the last segment, not the hold-still extension.
      double tau;
      const int last = p.locate(T.sum(), &tau);
      for (int d = 0; d < 2; ++d)
        EXPECT_NEAR(evaluatePolynomial(p.segments()[last].coeffs.row(d), tau, k), tail(k, d), 1e-8);
    }
    double t = 0.0;
    for (int j = 0; j + 1 < n; ++j) {
      t += T(j);
      EXPECT_TRUE(p.evaluate(t - 1e-12).isApprox(wp.row(j).transpose(), 1e-8));
      for (int k = 0; k <= 2 * s - 2; ++k)  // C^(2s-2) at the waypoints
        EXPECT_NEAR((p.evaluate(t - 1e-9, k) - p.evaluate(t + 1e-9, k)).norm(), 0.0, 1e-5) << "k " << k;
    }
  }
}

TEST(MincoSpline, SensitivitiesMatchFiniteDifferences) {
  const int s = 3, n = 3;
  MincoSpline sp(s, 3);
  Eigen::MatrixXd head = Eigen::MatrixXd::Random(s, 3), tail = Eigen::MatrixXd::Random(s, 3);
  Eigen::MatrixXd wp = Eigen::MatrixXd::Random(n - 1, 3);
  Eigen::VectorXd T(n);
  T << 1.2, 0.8, 1.7;
  sp.build(head, tail, wp, T, true);
  const double h = 1e-6;
  for (int l = 0; l < n; ++l) {
    Eigen::VectorXd Tp = T, Tm = T;
    Tp(l) += h;
    Tm(l) -= h;
    MincoSpline a(s, 3), b(s, 3);
    a.build(head, tail, wp, Tp, false);
    b.build(head, tail, wp, Tm, false);
    const Eigen::MatrixXd fd = (a.coeffs() - b.coeffs()) / (2 * h);
    EXPECT_LT((fd - sp.dCdDuration(l)).norm(), 1e-5 * (1.0 + fd.norm())) << "T" << l;
  }
  for (int j = 0; j + 1 < n; ++j) {
    Eigen::MatrixXd wpp = wp;
    wpp(j, 1) += 1.0;  // linear in the waypoints: a unit step is exact
    MincoSpline a(s, 3);
    a.build(head, tail, wpp, T, false);
    EXPECT_LT((a.coeffs().col(1) - sp.coeffs().col(1) - sp.dCdWaypoint().col(j)).norm(), 1e-9);
  }
  Eigen::MatrixXd tp = tail;
  tp(0, 2) += 1.0;
  MincoSpline a(s, 3);
  a.build(head, tp, wp, T, false);
  EXPECT_LT((a.coeffs().col(2) - sp.coeffs().col(2) - sp.dCdTailValue()).norm(), 1e-9);
}

TEST(RobotModel, AttitudeJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    const double yaw = 2.0 * u(rng);
    const AttitudeJacobian J = attitudeWithJacobian(a, yaw);
    EXPECT_TRUE(J.R.isApprox(attitudeFromFlatOutputs(a, yaw), 1e-12));
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d ap = a, am = a;
      ap(k) += h;
      am(k) -= h;
      const Eigen::Matrix3d fd = (attitudeFromFlatOutputs(ap, yaw) - attitudeFromFlatOutputs(am, yaw)) / (2 * h);
      EXPECT_LT((fd - J.dR_dacc[k]).norm(), 1e-7);
    }
    const Eigen::Matrix3d fd = (attitudeFromFlatOutputs(a, yaw + h) - attitudeFromFlatOutputs(a, yaw - h)) / (2 * h);
    EXPECT_LT((fd - J.dR_dyaw).norm(), 1e-7);
  }
}

TEST(RobotModel, HullVertexJacobianMatchesFiniteDifferences) {
  const RobotConfig robot;
  const Eigen::Vector2d th(0.9, -0.4);
  std::vector<PointJointJacobian> d;
  const auto v = robotHullVerticesBody(robot, th, &d);
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d tp = th, tm = th;
    tp(j) += h;
    tm(j) -= h;
    const auto vp = robotHullVerticesBody(robot, tp), vm = robotHullVerticesBody(robot, tm);
    for (size_t k = 0; k < v.size(); ++k) EXPECT_LT(((vp[k] - vm[k]) / (2 * h) - d[k].col(j)).norm(), 1e-8);
  }
}

class NlpGradient : public ::testing::TestWithParam<std::tuple<DirectionMode, Envelope, int>> {};

// Cost, every sampled row and the terminal rows of nlp against central differences at three
// random points.
void expectGradientsMatchFiniteDifferences(CoupledNlp& nlp, unsigned seed) {
  const int n = nlp.numSegments();
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd z = randomZ(nlp, rng);
    const int nz = nlp.numVariables();
    const double h = 1e-6;
    // Cost.
    Eigen::VectorXd g;
    nlp.cost(z, &g);
    for (int i = 0; i < nz; ++i) {
      Eigen::VectorXd zp = z, zm = z;
      zp(i) += h;
      zm(i) -= h;
      const double fd = (nlp.cost(zp, nullptr) - nlp.cost(zm, nullptr)) / (2 * h);
      EXPECT_NEAR(g(i), fd, 1e-5 * (1.0 + std::abs(fd))) << "cost d/dz" << i;
    }
    // Every sampled row, at interior and end samples of every segment.
    for (int seg = 0; seg < n; ++seg)
      for (double frac : {0.0, 0.37, 1.0}) {
        Eigen::VectorXd v;
        Eigen::MatrixXd J;
        nlp.sampleRows(z, {seg, frac}, &v, &J);
        Eigen::MatrixXd fd(v.size(), nz);
        for (int i = 0; i < nz; ++i) {
          Eigen::VectorXd zp = z, zm = z, vp, vm;
          zp(i) += h;
          zm(i) -= h;
          nlp.sampleRows(zp, {seg, frac}, &vp, nullptr);
          nlp.sampleRows(zm, {seg, frac}, &vm, nullptr);
          fd.col(i) = (vp - vm) / (2 * h);
        }
        const bool fixed_end = nlp.setup().window_end && seg == n - 1 && frac == 1.0;
        if ((seg > 0 || frac > 0.0) && !fixed_end) {
          EXPECT_GT(J.cwiseAbs().maxCoeff(), 1e-6);  // not vacuous (t = 0 and a window's end are fixed)
        }
        const double err = (fd - J).cwiseAbs().maxCoeff();
        EXPECT_LT(err, 1e-5 * (1.0 + fd.cwiseAbs().maxCoeff())) << "seg " << seg << " frac " << frac;
      }
    // Terminal (direction range) rows.
    Eigen::VectorXd v;
    Eigen::MatrixXd J;
    nlp.terminalRows(z, &v, &J);
    for (int i = 0; i < nz && v.size() > 0; ++i) {
      Eigen::VectorXd zp = z, zm = z, vp, vm;
      zp(i) += h;
      zm(i) -= h;
      nlp.terminalRows(zp, &vp, nullptr);
      nlp.terminalRows(zm, &vm, nullptr);
      EXPECT_LT(((vp - vm) / (2 * h) - J.col(i)).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST_P(NlpGradient, CostAndRowsMatchFiniteDifferences) {
  const auto [mode, env, n] = GetParam();
  CoupledNlp nlp(makeSetup(mode, env, n));
  expectGradientsMatchFiniteDifferences(nlp, 42 + n);
}

TEST(CoupledNlp, HeadingTermGradientsMatchFiniteDifferences) {
  for (const int n : {2, 4}) {
    NlpSetup s = makeSetup(DirectionMode::kRange, Envelope::kPolyhedron, n);
    s.config.weights.heading = 3.0;
    for (int j = 0; j + 1 < n; ++j) s.heading_ref.push_back(j == 1 ? std::nan("") : 1.1 - 0.7 * j);
    CoupledNlp drawn(s);
    expectGradientsMatchFiniteDifferences(drawn, 7 + n);
    // The term is there: yaws away from their bearings cost more than without it.
    CoupledNlp free_yaw(makeSetup(DirectionMode::kRange, Envelope::kPolyhedron, n));
    std::mt19937 rng(3);
    const Eigen::VectorXd z = randomZ(drawn, rng);
    EXPECT_GT(drawn.cost(z, nullptr), free_yaw.cost(z, nullptr) + 1e-3);
  }
}

TEST(CoupledNlp, HeadingReferencesFollowTheTravelAcrossTheCut) {
  // Along +x, then -y, then -x, each bearing continued from the one before (from the start yaw
  // first), then a step too short to face.
  const std::vector<Eigen::Vector3d> w = {{1, 0, 1}, {1, -1, 1}, {0, -1, 1.5}, {0.02, -1, 1.5}};
  const std::vector<double> ref = headingReferences(Eigen::Vector3d(0, 0, 1), 3.5, w);
  ASSERT_EQ(ref.size(), w.size());
  EXPECT_NEAR(ref[0], 2 * M_PI, 1e-12);  // nearest to the start yaw 3.5 rad
  EXPECT_NEAR(ref[1], 2 * M_PI - M_PI / 2, 1e-12);
  EXPECT_NEAR(ref[2], 2 * M_PI - M_PI, 1e-12);
  EXPECT_TRUE(std::isnan(ref[3]));
}

StartState windowEnd() {
  StartState e;
  e.position = {2.5, 0.4, 1.3};
  e.velocity = {0.3, 0.1, -0.05};
  e.acceleration = {-0.2, 0.1, 0.05};
  e.yaw = 0.5;
  e.yaw_rate = -0.04;
  e.joints = jointVector({1.0, -0.4});
  e.joint_rates = jointVector({0.02, 0.06});
  return e;
}

TEST(CoupledNlp, WindowEndGradientsMatchFiniteDifferences) {
  for (int n : {1, 3}) {
    NlpSetup s = makeSetup(DirectionMode::kNone, Envelope::kPolyhedron, n);
    s.final_map = FinalConfigMap();
    s.window_end = windowEnd();
    CoupledNlp nlp(s);
    EXPECT_EQ(nlp.numVariables(), n + 6 * (n - 1));
    EXPECT_EQ(nlp.numTerminalRows(), 0);
    expectGradientsMatchFiniteDifferences(nlp, 5 + n);
  }
}

TEST(CoupledNlp, WindowEndsInItsGivenState) {
  // A window that does not reach the goal ends exactly in window_end, whatever z is; a
  // final-configuration parameter beside it is refused.
  NlpSetup s = makeSetup(DirectionMode::kRange, Envelope::kPolyhedron, 3);
  EXPECT_THROW(
      {
        NlpSetup bad = s;
        bad.window_end = windowEnd();
        CoupledNlp nlp(bad);
      },
      std::invalid_argument);
  s.final_map = FinalConfigMap();
  s.window_end = windowEnd();
  CoupledNlp nlp(s);
  std::mt19937 rng(11);
  const CoupledTrajectory traj = nlp.trajectory(randomZ(nlp, rng));
  const CoupledState e = traj.sample(s.robot, traj.duration());
  const StartState& w = *s.window_end;
  EXPECT_LT((e.position - w.position).norm(), 1e-9);
  EXPECT_LT((e.velocity - w.velocity).norm(), 1e-9);
  EXPECT_LT((e.acceleration - w.acceleration).norm(), 1e-9);
  EXPECT_NEAR(e.yaw, w.yaw, 1e-9);
  EXPECT_NEAR(e.yaw_rate, w.yaw_rate, 1e-9);
  EXPECT_LT((e.joints - w.joints).norm(), 1e-9);
  EXPECT_LT((e.joint_rates - w.joint_rates).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Modes, NlpGradient,
                         ::testing::Values(std::make_tuple(DirectionMode::kNone, Envelope::kPolyhedron, 1),
                                           std::make_tuple(DirectionMode::kNone, Envelope::kPolyhedron, 3),
                                           std::make_tuple(DirectionMode::kFixed, Envelope::kPolyhedron, 2),
                                           std::make_tuple(DirectionMode::kRange, Envelope::kPolyhedron, 3),
                                           std::make_tuple(DirectionMode::kNone, Envelope::kSphere, 3)));

TEST(CoupledNlp, EndStateEliminatesTheGoal) {
  // For any z the trajectory ends at rest with the end effector exactly on the goal.
  for (DirectionMode mode : {DirectionMode::kNone, DirectionMode::kFixed, DirectionMode::kRange}) {
    NlpSetup s = makeSetup(mode, Envelope::kPolyhedron, 3);
    CoupledNlp nlp(s);
    std::mt19937 rng(7);
    const Eigen::VectorXd z = randomZ(nlp, rng);
    const CoupledTrajectory traj = nlp.trajectory(z);
    const CoupledState e = traj.sample(s.robot, traj.duration());
    EXPECT_LT((e.ee_position - s.goal.position).norm(), 1e-9);
    EXPECT_LT(e.acceleration.norm(), 1e-9);
    const CoupledState b = traj.sample(s.robot, 0.0);
    EXPECT_LT((b.position - s.start.position).norm(), 1e-12);
    EXPECT_LT((b.velocity - s.start.velocity).norm(), 1e-12);
    EXPECT_LT((b.acceleration - s.start.acceleration).norm(), 1e-12);
    EXPECT_NEAR(b.yaw_rate, s.start.yaw_rate, 1e-12);
    EXPECT_LT((b.joint_rates - s.start.joint_rates).norm(), 1e-12);
  }
}

TEST(CoupledNlp, TrajectoryCostsMatchTheNlpTerms) {
  // The quadrature of an assembled trajectory's cost terms agrees with the NLP's exact ones.
  for (int n : {1, 3}) {
    CoupledNlp nlp(makeSetup(DirectionMode::kRange, Envelope::kPolyhedron, n));
    std::mt19937 rng(3 + n);
    const Eigen::VectorXd z = randomZ(nlp, rng);
    double cx = 0, cpsi = 0, cth = 0;
    nlp.cost(z, nullptr, &cx, &cpsi, &cth);
    const detail::TrajectoryCosts c = detail::trajectoryCosts(nlp.trajectory(z));
    EXPECT_NEAR(c.x, cx, 1e-9 * (1 + cx));
    EXPECT_NEAR(c.psi, cpsi, 1e-9 * (1 + cpsi));
    EXPECT_NEAR(c.theta, cth, 1e-9 * (1 + cth));
    EXPECT_GT(cx, 1e-6);
  }
}

TEST(CoupledNlp, DenseCheckClearanceIsTheExactMinimumOverItsSamples) {
  // The dense check skips faces far from the CoM; its minimum must still be the brute-force
  // minimum of hull vertex slack over every face at the same instants.
  for (int n : {1, 3}) {
    NlpSetup s = makeSetup(DirectionMode::kNone, Envelope::kPolyhedron, n);
    CoupledNlp nlp(s);
    std::mt19937 rng(21 + n);
    const Eigen::VectorXd z = randomZ(nlp, rng);
    const double dt = 0.01;
    const DenseCheck dc = nlp.denseCheck(z, dt);
    const CoupledTrajectory traj = nlp.trajectory(z);
    double brute = 1e9, t0 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double Ti = z(nlp.idxT(i));
      const int steps = std::max(1, static_cast<int>(std::ceil(Ti / dt)));
      const am_mapping::Polyhedron& poly = s.polyhedra[i];
      for (int k = 0; k <= steps; ++k) {
        // Evaluate inside segment i (the last instant of i belongs to it, not to i + 1).
        const double t = std::min(t0 + Ti * k / steps, t0 + Ti * (1.0 - 1e-12));
        const CoupledState st = traj.sample(s.robot, t);
        for (const Eigen::Vector3d& v : robotHullVerticesBody(s.robot, st.joints)) {
          const Eigen::Vector3d w = st.position + st.R_W_B * v;
          brute = std::min(brute, (poly.b - poly.A * w).minCoeff());
        }
      }
      t0 += Ti;
    }
    EXPECT_NEAR(dc.min_clearance, brute, 1e-6) << n;
  }
}

TEST(CoupledNlp, BoundedDenseCheckEqualsVisitingEverySample) {
  // kBounded skips the groups of samples a bound rules out: minimum clearance, largest violation,
  // path length and the worst instants must be those of visiting every sample, on trajectories
  // that violate (random waypoints, fast) and that do not (the same slowed down), for both
  // envelopes, at the verification's 1 ms and the solver's 10 ms, over each prefix of segments.
  int checks = 0, fewer = 0;
  for (Envelope env : {Envelope::kPolyhedron, Envelope::kSphere})
    for (int n : {1, 3}) {
      NlpSetup s = makeSetup(DirectionMode::kNone, env, n);
      s.config.sphere_radius = 0.3;
      CoupledNlp nlp(s);
      std::mt19937 rng(7 + n);
      for (int trial = 0; trial < 40; ++trial) {
        Eigen::VectorXd z = randomZ(nlp, rng);
        z.head(n) *= 1.0 + 0.25 * (trial % 8);
        for (double dt : {1e-3, 1e-2})
          for (int segments = 1; segments <= n; ++segments) {
          const DenseCheck all = nlp.denseCheck(z, dt, segments, DenseSampling::kEverySample);
          const DenseCheck bounded = nlp.denseCheck(z, dt, segments, DenseSampling::kBounded);
          ++checks;
          fewer += bounded.samples < all.samples / 2;
          EXPECT_EQ(bounded.min_clearance, all.min_clearance) << trial;
          EXPECT_EQ(bounded.max_violation, all.max_violation) << trial;
          EXPECT_EQ(bounded.path_length, all.path_length) << trial;
          ASSERT_EQ(bounded.worst.size(), all.worst.size()) << trial;
          for (size_t k = 0; k < all.worst.size(); ++k) {
            EXPECT_EQ(bounded.worst[k].segment, all.worst[k].segment) << trial;
            EXPECT_EQ(bounded.worst[k].fraction, all.worst[k].fraction) << trial;
          }
        }
      }
    }
  // The bound must also pay: most checks visit less than half the samples.
  EXPECT_GT(fewer, checks / 2) << fewer << " of " << checks;
}

TEST(MotionBound, HoldsAtEveryInstantWithinItsHalfWidth) {
  // Random quintic position, cubic yaw and joints (and, every other trial, the body only turning
  // on the spot): every rate, joint angle and the speed of every hull vertex (central differences
  // of x + R v(theta)) stay within the bound around tau.
  const RobotConfig robot;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int bounded = 0;
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 3> cp;  // column d: coefficients of axis d, contiguous
    Eigen::Vector4d cy;
    Eigen::Matrix<double, 4, 2> cj;
    for (int k = 0; k < 6; ++k)
      for (int d = 0; d < 3; ++d) cp(k, d) = u(rng) / (1 + k * k);
    for (int k = 0; k < 4; ++k) {
      cy(k) = 0.3 * u(rng);
      cj(k, 0) = 0.5 * u(rng) + (k == 0 ? 1.0 : 0.0);
      cj(k, 1) = 0.5 * u(rng);
    }
    if (trial % 2) {  // the body turning on the spot: the attitude-rate term alone
      cp.bottomRows(5).setZero();
      cj.bottomRows(3).setZero();
      cy *= 5.0;
    }
    SegmentPolynomials sp;
    for (int d = 0; d < 3; ++d) sp.position[d] = {cp.col(d).data(), 6, 1};
    sp.yaw = {cy.data(), 4, 1};
    sp.num_joints = 2;
    for (int d = 0; d < 2; ++d) sp.joints[d] = {cj.col(d).data(), 4, 1};
    const double tau = 1.0 + u(rng), hw = 0.05 + 0.1 * (u(rng) + 1.0);
    const MotionBound b = boundMotion(sp, tau, hw, hullRadius(robot), armReach(robot));
    bounded += b.bounded;
    const auto world = [&](double t) {
      Eigen::Vector3d x, a;
      for (int d = 0; d < 3; ++d) x(d) = sp.position[d].derivative(t, 0), a(d) = sp.position[d].derivative(t, 2);
      const Eigen::Vector2d th(sp.joints[0].derivative(t, 0), sp.joints[1].derivative(t, 0));
      const Eigen::Matrix3d R = attitudeFromFlatOutputs(a, sp.yaw.derivative(t, 0));
      std::vector<Eigen::Vector3d> w;
      for (const auto& v : robotHullVerticesBody(robot, th)) w.push_back(x + R * v);
      return w;
    };
    for (int k = 0; k <= 40; ++k) {
      const double t = tau - hw + 2.0 * hw * k / 40.0;
      for (int d = 0; d < 3; ++d) {
        EXPECT_LE(std::abs(sp.position[d].derivative(t, 1)), b.speed_max(d) + 1e-12);
        EXPECT_LE(std::abs(sp.position[d].derivative(t, 2)), b.accel_max(d) + 1e-12);
      }
      EXPECT_LE(std::abs(sp.yaw.derivative(t, 1)), b.yaw_rate_max + 1e-12);
      for (int d = 0; d < 2; ++d) {
        EXPECT_LE(std::abs(sp.joints[d].derivative(t, 1)), b.joint_rate_max(d) + 1e-12);
        EXPECT_GE(sp.joints[d].derivative(t, 0), b.joint_low(d) - 1e-12);
        EXPECT_LE(sp.joints[d].derivative(t, 0), b.joint_high(d) + 1e-12);
      }
      if (!b.bounded || k == 0 || k == 40) continue;
      const double h = 1e-6;
      const auto wp = world(t + h), wm = world(t - h);
      for (size_t v = 0; v < wp.size(); ++v) {
        EXPECT_LE((wp[v] - wm[v]).norm() / (2 * h), b.hull_speed + 1e-6) << trial;
        worst_ratio = std::max(worst_ratio, (wp[v] - wm[v]).norm() / (2 * h) / b.hull_speed);
      }
    }
  }
  EXPECT_GT(bounded, 150);
  std::printf("largest hull speed / bound: %.3f\n", worst_ratio);
}
