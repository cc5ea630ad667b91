// The bridge's safety envelope (TrajectoryGuard): every plan of the shipped scenarios passes,
// each crafted fault is refused with its kind, the dense check's acceptance follows the
// analytic peaks of random moves, and the start and step checks bound what may be streamed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_guard.h"

using namespace am_planning;

namespace {

TrajectoryGuardConfig fenceConfig() {
  TrajectoryGuardConfig c;  // limits of config/bridge.yaml (the paper's)
  c.geofence_min = Eigen::Vector3d(-2.5, -3.5, -0.5);
  c.geofence_max = Eigen::Vector3d(2.5, 3.5, 3.0);
  return c;
}

/// Rest-to-rest quintic from p0 by `delta` in T; yaw and joints cubic rest to rest.
CoupledTrajectory move(const Eigen::Vector3d& p0, const Eigen::Vector3d& delta, double T, double yaw0 = 0.0,
                       double dyaw = 0.0, const Eigen::Vector2d& q0 = {0.6, -0.9},
                       const Eigen::Vector2d& dq = {0.0, 0.0}) {
  PolynomialSegment pos, yaw, jnt;
  pos.duration = yaw.duration = jnt.duration = T;
  pos.coeffs = Eigen::MatrixXd::Zero(3, 6);
  pos.coeffs.col(0) = p0;
  pos.coeffs.col(3) = 10 * delta / std::pow(T, 3);
  pos.coeffs.col(4) = -15 * delta / std::pow(T, 4);
  pos.coeffs.col(5) = 6 * delta / std::pow(T, 5);
  yaw.coeffs = Eigen::MatrixXd::Zero(1, 4);
  yaw.coeffs(0, 0) = yaw0;
  yaw.coeffs(0, 2) = 3 * dyaw / (T * T);
  yaw.coeffs(0, 3) = -2 * dyaw / (T * T * T);
  jnt.coeffs = Eigen::MatrixXd::Zero(2, 4);
  jnt.coeffs.col(0) = q0;
  jnt.coeffs.col(2) = 3 * dq / (T * T);
  jnt.coeffs.col(3) = -2 * dq / (T * T * T);
  CoupledTrajectory t;
  t.position = PiecewisePolynomial({pos});
  t.yaw = PiecewisePolynomial({yaw});
  t.joints = PiecewisePolynomial({jnt});
  return t;
}

/// The same signal with its first segment's coefficients replaced.
PiecewisePolynomial withCoeffs(const PiecewisePolynomial& p, const Eigen::MatrixXd& c) {
  std::vector<PolynomialSegment> segs = p.segments();
  segs[0].coeffs = c;
  return PiecewisePolynomial(segs);
}

/// The same trajectory as two segments split at `at` (s): the head keeps the coefficients
/// over a shorter duration, the tail is tailFrom(at).
PiecewisePolynomial split(const PiecewisePolynomial& p, double at) {
  PolynomialSegment head = p.segments()[0];
  head.duration = at;
  std::vector<PolynomialSegment> segs{head};
  const PiecewisePolynomial tail = p.tailFrom(at);
  for (const auto& s : tail.segments()) segs.push_back(s);
  return PiecewisePolynomial(segs);
}

CoupledTrajectory twoSegments(const CoupledTrajectory& t, double at) {
  return CoupledTrajectory{split(t.position, at), split(t.yaw, at), split(t.joints, at)};
}

const Eigen::Vector3d kP0(-1.0, 0.0, 0.6);

}  // namespace

TEST(TrajectoryGuard, EveryPlanOfTheShippedScenariosPasses) {
  for (const char* name : {"s1", "s2a", "s2b"}) {
    const io::Scenario sc = io::loadScenario(std::string(AM_CONFIG_DIR) + "/scenarios/" + name + ".yaml");
    PlannerConfig cfg = sc.planner;
    cfg.max_solve_time_s = 60.0;
    cfg.corridor.jps_time_limit_s = 60.0;
    const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
    for (Envelope env : {Envelope::kPolyhedron, Envelope::kSphere}) {
      cfg.envelope = env;
      const PlanResult res = CoupledPlanner(sc.robot, cfg).plan(sc.request, *map);
      ASSERT_TRUE(res.ok()) << name << ": " << res.reason;
      TrajectoryGuardConfig g;
      g.geofence_min = sc.map.bounds_min;
      g.geofence_max = sc.map.bounds_max;
      g.v_max = cfg.limits.v_max;
      g.a_max = cfg.limits.a_max;
      g.yaw_rate_max = cfg.limits.yaw_rate_max;
      g.joint_rate_max = cfg.limits.joint_rate_max;
      g.joint_min = sc.robot.jointMin();
      g.joint_max = sc.robot.jointMax();
      g.robot = sc.robot;
      const GuardCheck r = TrajectoryGuard(g).checkTrajectory(res.trajectory);
      EXPECT_TRUE(r.ok()) << name << " (" << static_cast<int>(env) << "): " << r.reason;
      // ... and its own start matches the scenario's start state exactly.
      CoupledState start;
      start.position = sc.request.start.position;
      start.yaw = sc.request.start.yaw;
      start.joints = sc.request.start.joints;
      EXPECT_TRUE(TrajectoryGuard(g).checkStart(res.trajectory.sample(g.robot, 0.0), start).ok()) << name;
    }
  }
}

TEST(TrajectoryGuard, RefusesEachCraftedFaultWithItsKind) {
  const TrajectoryGuard guard(fenceConfig());
  const CoupledTrajectory ok = move(kP0, {0.8, 0.3, 0.3}, 6.0, 0.0, 0.2, {0.6, -0.9}, {0.3, 0.3});
  ASSERT_TRUE(guard.checkTrajectory(ok).ok()) << guard.checkTrajectory(ok).reason;

  struct Case {
    const char* what;
    CoupledTrajectory traj;
    GuardFault fault;
    const char* reason_part;
  };
  std::vector<Case> cases;
  cases.push_back({"CoM beyond the fence", move(kP0, {0.0, 0.0, 3.0}, 20.0), GuardFault::kGeofence, "multirotor"});
  // The CoM stays at z = -0.2 (inside) but the hanging arm reaches below -0.5.
  {
    CoupledTrajectory t = move(kP0, {0.0, 0.0, -0.8}, 8.0, 0.0, 0.0, {1.57, 0.0});
    cases.push_back({"end-effector beyond the fence", t, GuardFault::kGeofence, "end-effector"});
  }
  // 1.875 m/s peak, 0.72 m/s^2: only the velocity is beyond its limit.
  cases.push_back({"too fast", move(kP0, {8.0, 0.0, 0.0}, 8.0), GuardFault::kDynamicLimit, "velocity x"});
  cases.push_back({"accelerating too hard", move(kP0, {0.0, 1.0, 0.0}, 2.0), GuardFault::kDynamicLimit,
                   "acceleration y"});
  cases.push_back({"yawing too fast", move(kP0, {0.0, 0.0, 0.0}, 4.0, 0.0, 1.0), GuardFault::kDynamicLimit,
                   "yaw rate"});
  cases.push_back({"joint too fast", move(kP0, {0, 0, 0}, 2.0, 0.0, 0.0, {0.6, -0.9}, {0.0, 0.5}),
                   GuardFault::kDynamicLimit, "joint 2 rate"});
  cases.push_back({"joint beyond its limit", move(kP0, {0, 0, 0}, 20.0, 0.0, 0.0, {0.6, -0.9}, {-0.5, 0.0}),
                   GuardFault::kJointLimit, "joint 1"});
  {
    CoupledTrajectory t = ok;
    Eigen::MatrixXd c = t.position.segments()[0].coeffs;
    c(1, 4) = std::numeric_limits<double>::quiet_NaN();
    t.position = withCoeffs(t.position, c);
    cases.push_back({"NaN coefficient", t, GuardFault::kNonFinite, "not finite"});
  }
  {
    CoupledTrajectory t = ok;
    Eigen::MatrixXd c = t.joints.segments()[0].coeffs;
    c(0, 3) = std::numeric_limits<double>::infinity();
    t.joints = withCoeffs(t.joints, c);
    cases.push_back({"inf coefficient", t, GuardFault::kNonFinite, "not finite"});
  }
  {
    CoupledTrajectory t = twoSegments(ok, 2.0);
    std::vector<PolynomialSegment> segs = t.position.segments();
    segs[1].coeffs(2, 0) += 0.05;  // z jumps 5 cm at t = 2 s
    t.position = PiecewisePolynomial(segs);
    cases.push_back({"jump at a segment boundary", t, GuardFault::kDiscontinuity, "position derivative 0"});
  }
  {
    CoupledTrajectory t = ok;
    t.position = withCoeffs(t.position, t.position.segments()[0].coeffs.leftCols(1));
    cases.push_back({"position degree 0", t, GuardFault::kMalformed, "degree 0"});
  }
  {
    CoupledTrajectory t = ok;
    t.yaw = PiecewisePolynomial();
    cases.push_back({"missing yaw", t, GuardFault::kMalformed, "dimensions"});
  }
  {
    CoupledTrajectory t = ok;
    t.joints = twoSegments(ok, 1.0).joints;
    cases.push_back({"segment counts differ", t, GuardFault::kMalformed, "segments"});
  }
  cases.push_back({"empty", CoupledTrajectory{}, GuardFault::kMalformed, "no segments"});
  cases.push_back({"longer than max_duration_s", move(kP0, {0, 0, 0}, 400.0), GuardFault::kMalformed, "lasts"});

  for (const Case& c : cases) {
    const GuardCheck r = guard.checkTrajectory(c.traj);
    EXPECT_EQ(r.fault, c.fault) << c.what << ": " << r.reason;
    EXPECT_NE(r.reason.find(c.reason_part), std::string::npos) << c.what << ": " << r.reason;
  }
  // Splitting a valid trajectory exactly keeps it valid (the boundary check is not spurious).
  EXPECT_TRUE(guard.checkTrajectory(twoSegments(ok, 2.0)).ok()) << guard.checkTrajectory(twoSegments(ok, 2.0)).reason;
}

TEST(TrajectoryGuard, AcceptanceOfRandomMovesFollowsTheirAnalyticPeaks) {
  // A quintic rest-to-rest move by D in T peaks at 15/8 D/T (velocity, at T/2) and
  // 10/sqrt(3) D/T^2 (acceleration). Far from the limit (+- 3 %) the verdict must follow.
  const TrajectoryGuard guard(fenceConfig());
  const double f = 1.0 + guard.config().limit_tolerance;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> len(0.1, 2.0), dur(0.5, 6.0);
  int accepted = 0, refused = 0;
  for (int i = 0; i < 400; ++i) {
    const double D = len(rng), T = dur(rng);
    const double v_ratio = 15.0 / 8.0 * D / T / (1.5 * f), a_ratio = 10.0 / std::sqrt(3.0) * D / (T * T) / (1.0 * f);
    const double worst = std::max(v_ratio, a_ratio);
    if (std::abs(worst - 1.0) < 0.03) continue;
    const GuardCheck r = guard.checkTrajectory(move(Eigen::Vector3d(-1.0, -1.0, 0.6), {D, 0.0, 0.0}, T));
    if (worst < 1.0) {
      EXPECT_TRUE(r.ok()) << "D " << D << " T " << T << ": " << r.reason;
      ++accepted;
    } else {
      EXPECT_EQ(r.fault, GuardFault::kDynamicLimit) << "D " << D << " T " << T;
      ++refused;
    }
  }
  EXPECT_GT(accepted, 50);
  EXPECT_GT(refused, 50);
}

TEST(TrajectoryGuard, StartMustMatchTheCommand) {
  const TrajectoryGuard guard(fenceConfig());
  CoupledState ref, s;
  ref.position = kP0;
  ref.yaw = 3.1;
  ref.joints = jointVector({0.6, -0.9});
  s = ref;
  s.yaw = -3.1;  // across +-pi: 0.083 rad apart
  EXPECT_TRUE(guard.checkStart(s, ref).ok());
  s.position.x() += 0.25;
  EXPECT_EQ(guard.checkStart(s, ref).fault, GuardFault::kStartOffset);
  s = ref;
  s.velocity.z() = 0.5;
  EXPECT_NE(guard.checkStart(s, ref).reason.find("velocity"), std::string::npos);
  s = ref;
  s.joints(1) += 0.2;
  EXPECT_NE(guard.checkStart(s, ref).reason.find("joints"), std::string::npos);
  s = ref;
  s.position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.checkStart(s, ref).ok());
}

TEST(TrajectoryGuard, StepsBoundedByTheLimitsOverOnePeriod) {
  const TrajectoryGuard guard(fenceConfig());
  const double dt = 0.02, f = 1.05;
  CoupledState a, b;
  a.position = kP0;
  a.joints = jointVector({0.6, -0.9});
  b = a;
  b.position.x() += 1.5 * f * dt * 0.99;  // the fastest allowed motion
  b.velocity.x() = 1.0 * f * dt * 0.99;
  b.yaw = 0.1 * f * dt * 0.99;
  b.joints(0) += 0.2 * f * dt * 0.99;
  EXPECT_TRUE(guard.checkStep(a, b, dt, false, true).ok()) << guard.checkStep(a, b, dt, false, true).reason;
  CoupledState c = b;
  c.position.x() = a.position.x() + 1.5 * f * dt * 1.02;
  EXPECT_EQ(guard.checkStep(a, c, dt, false, true).fault, GuardFault::kSetpointJump);
  // The same step over a longer period (a late tick) is fine.
  EXPECT_TRUE(guard.checkStep(a, c, 2 * dt, false, true).ok());
  c = b;
  c.velocity.x() = 0.5;  // velocity jumps 0.5 m/s in 20 ms
  EXPECT_NE(guard.checkStep(a, c, dt, false, true).reason.find("velocity"), std::string::npos);
  EXPECT_TRUE(guard.checkStep(a, c, dt, false, false).ok());  // a hold's velocity is not checked
  c = b;
  c.yaw = -0.05;
  EXPECT_NE(guard.checkStep(a, c, dt, false, true).reason.find("yaw"), std::string::npos);
  c = b;
  c.joints(1) += 0.05;
  EXPECT_NE(guard.checkStep(a, c, dt, false, true).reason.find("joint 2"), std::string::npos);
  // At a takeover the start offsets are allowed on top, not more.
  c = b;
  c.position.y() += 0.15;
  EXPECT_FALSE(guard.checkStep(a, c, dt, false, true).ok());
  EXPECT_TRUE(guard.checkStep(a, c, dt, true, true).ok());
  c.position.y() += 0.1;
  EXPECT_FALSE(guard.checkStep(a, c, dt, true, true).ok());
  c = b;
  c.position.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(guard.checkStep(a, c, dt, true, true).ok());
}

TEST(TrajectoryGuard, ConfigNeedsAFenceAndSaneLimits) {
  TrajectoryGuardConfig c;
  EXPECT_NE(c.validate().find("geofence_min and geofence_max must be set"), std::string::npos);
  EXPECT_THROW(TrajectoryGuard{c}, std::invalid_argument);
  c = fenceConfig();
  EXPECT_EQ(c.validate(), "");
  c.geofence_max.z() = -1.0;
  c.v_max.y() = 0.0;
  c.yaw_rate_max = std::numeric_limits<double>::quiet_NaN();
  c.limit_tolerance = 2.0;
  c.check_dt = 0.5;
  const std::string why = c.validate();
  for (const char* part : {"geofence_min", "v_max[1]", "yaw_rate_max", "limit_tolerance", "check_dt"})
    EXPECT_NE(why.find(part), std::string::npos) << part << " in " << why;
}
