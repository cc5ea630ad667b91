// Planner stages of issue 12: the search-clearance ladder and the trapezoidal time allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "../../src/planner/planner_time_allocation.h"
#include "../../src/planner/planner_window.h"
#include "am_planning/planner/planner.h"

using namespace am_planning;

TEST(SearchClearances, GenerousToTightDownToWhatTheHullPasses) {
  const RobotConfig robot;
  PlannerConfig cfg;
  const std::vector<double> c = searchClearances(robot, cfg, Eigen::Vector2d(0.6, -0.9), 0.1);
  ASSERT_GE(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c.front(), cfg.corridor.inflation_radius);
  for (size_t k = 1; k < c.size(); ++k) {
    EXPECT_LT(c[k], c[k - 1]);
    EXPECT_LE(c[k - 1] - c[k], 0.05 + 1e-9);
  }
  // The hull at (0.6, -0.9) is ~0.22 m high (rotor plane to elbow): the tightest clearance is
  // half of that, above one voxel, and far below half the rotor span (0.345 m).
  EXPECT_GE(c.back(), 0.1 - 1e-12);
  EXPECT_LT(c.back(), 0.2);
  // A coarse map floors it at one voxel; a given minimum replaces the derived one.
  EXPECT_DOUBLE_EQ(searchClearances(robot, cfg, Eigen::Vector2d(0.6, -0.9), 0.25).back(), 0.25);
  cfg.min_search_clearance = 0.3;
  const std::vector<double> m = searchClearances(robot, cfg, Eigen::Vector2d(0.6, -0.9), 0.1);
  EXPECT_DOUBLE_EQ(m.back(), 0.3);
  cfg.min_search_clearance = cfg.corridor.inflation_radius;
  EXPECT_EQ(searchClearances(robot, cfg, Eigen::Vector2d(0.6, -0.9), 0.1).size(), 1u);
  // The sphere keeps its radius.
  cfg.envelope = Envelope::kSphere;
  const std::vector<double> s = searchClearances(robot, cfg, Eigen::Vector2d(0.6, -0.9), 0.1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s.front(), cfg.sphere_radius);
}

TEST(SearchClearances, BuildersAreSharedPerClearance) {
  CorridorBuilderSet set{am_mapping::CorridorConfig{}};
  const auto a = set.get(0.35), b = set.get(0.3500001), c = set.get(0.3);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_DOUBLE_EQ(c->config().inflation_radius, 0.3);
  EXPECT_THROW(set.get(-1.0), std::invalid_argument);
}

TEST(TimeAllocation, StraightLineIsOneTrapezoidAndTurnsAreSlower) {
  const double v = 1.5, a = 1.0;
  // 6 m straight in three pieces: the rest-to-rest trapezoid 6 / 1.5 + 1.5 / 1 = 5.5 s.
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {6, 0, 0}};
  const std::vector<double> t = detail::trapezoidalSegmentTimes(line, v, a);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0] + t[1] + t[2], 5.5, 1e-9);
  EXPECT_NEAR(t[0], t[2], 1e-9);  // symmetric
  // The same length with a right angle in the middle takes longer; a reversal stops.
  const std::vector<double> bend = detail::trapezoidalSegmentTimes({{0, 0, 0}, {3, 0, 0}, {3, 3, 0}}, v, a);
  EXPECT_GT(bend[0] + bend[1], 5.5);
  const std::vector<double> back = detail::trapezoidalSegmentTimes({{0, 0, 0}, {2, 0, 0}, {0, 0, 0}}, v, a);
  EXPECT_NEAR(back[0], 2.0 * std::sqrt(2.0 / a), 1e-9);  // 2 m rest to rest, v_max not reached
  // A zero-length piece takes no time.
  const std::vector<double> z = detail::trapezoidalSegmentTimes({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, v, a);
  EXPECT_EQ(z[0], 0.0);
  EXPECT_NEAR(z[1], 2.0, 1e-9);
}

TEST(SolveWindows, CoverEverySegmentOnceAndOnlyTheLastReachesTheGoal) {
  using am_planning::detail::solveWindows;
  EXPECT_EQ(solveWindows(3, 4, 2).size(), 1u);   // short corridor: one NLP
  EXPECT_EQ(solveWindows(9, 0, 1).size(), 1u);   // windows off
  EXPECT_THROW(solveWindows(9, 4, 4), std::invalid_argument);
  EXPECT_THROW(solveWindows(9, 4, 0), std::invalid_argument);
  EXPECT_THROW(solveWindows(0, 4, 2), std::invalid_argument);
  for (int n = 1; n <= 41; ++n)
    for (int size : {2, 3, 4, 6})
      for (int stride = 1; stride < size; ++stride) {
        const auto w = solveWindows(n, size, stride);
        int next = 0;  // the kept segments tile [0, n) in order
        for (size_t k = 0; k < w.size(); ++k) {
          EXPECT_EQ(w[k].first, next) << n << " " << size << " " << stride;
          EXPECT_LE(w[k].count, std::max(size, n <= size ? n : size));
          EXPECT_LE(w[k].first + w[k].count, n);
          EXPECT_EQ(w[k].last, k + 1 == w.size());
          EXPECT_EQ(w[k].keep, w[k].last ? w[k].count : stride);
          EXPECT_LT(w[k].keep, w[k].last ? w[k].count + 1 : w[k].count);  // a look-ahead remains
          next += w[k].keep;
        }
        EXPECT_EQ(next, n);
        EXPECT_EQ(w.back().first + w.back().count, n);
        // about n / stride windows: the work grows linearly with the corridor
        EXPECT_LE(static_cast<int>(w.size()), (n + stride - 1) / stride);
      }
}

TEST(SolveWindows, LookAheadsEndOnlyWhereTheRobotCanRest) {
  using am_planning::detail::solveWindows;
  for (int n = 5; n <= 30; ++n)
    for (int mod : {2, 3, 5}) {
      // Rest allowed at every mod-th waypoint only (mod = 5: often none within reach).
      const auto ok = [mod](int j) { return j % mod == 0; };
      const auto w = solveWindows(n, 4, 2, ok);
      int next = 0;
      for (const auto& win : w) {
        EXPECT_EQ(win.first, next);
        if (!win.last) {
          EXPECT_TRUE(ok(win.first + win.count - 1)) << n << " " << mod;
          EXPECT_GT(win.count, win.keep);
          EXPECT_LE(win.count, 6);
        }
        next += win.keep;
      }
      EXPECT_EQ(next, n);
    }
  // Nowhere to rest: one window to the goal.
  EXPECT_EQ(solveWindows(20, 4, 2, [](int) { return false; }).size(), 1u);
}

TEST(SolveWindows, AppendedSegmentsContinueInTime) {
  using namespace am_planning;
  auto channel = [](int dim, std::vector<double> durations, double value) {
    std::vector<PolynomialSegment> segs;
    for (double d : durations) segs.push_back({d, Eigen::MatrixXd::Constant(dim, 4, value)});
    return PiecewisePolynomial(segs);
  };
  CoupledTrajectory a{channel(3, {1.0, 2.0, 3.0}, 1.0), channel(1, {1.0, 2.0, 3.0}, 1.0), channel(2, {1.0, 2.0, 3.0}, 1.0)};
  CoupledTrajectory out;
  detail::appendSegments(a, 2, &out);
  detail::appendSegments(a, 3, &out);
  EXPECT_EQ(out.position.numSegments(), 5);
  EXPECT_EQ(out.joints.numSegments(), 5);
  EXPECT_DOUBLE_EQ(out.duration(), 3.0 + 6.0);
  EXPECT_DOUBLE_EQ(out.yaw.duration(), 9.0);
  EXPECT_THROW(detail::appendSegments(a, 4, &out), std::invalid_argument);
}

TEST(PlannerConfig, WindowParametersAreValidated) {
  am_planning::PlannerConfig c;
  EXPECT_EQ(c.validate(), "");
  c.window_segments = 0;  // off
  EXPECT_EQ(c.validate(), "");
  c.window_segments = 1;
  EXPECT_NE(c.validate().find("window_segments must be 0 (off) or >= 2"), std::string::npos);
  c.window_segments = 4;
  c.window_commit = 4;
  EXPECT_NE(c.validate().find("window_commit must be in [1, window_segments - 1]"), std::string::npos);
  c.window_commit = 0;
  EXPECT_NE(c.validate().find("window_commit"), std::string::npos);
}
