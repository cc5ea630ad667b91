// The windowed solve of long corridors (PlannerConfig::window_segments): a long slalom is
// planned window by window, the result is one trajectory that starts in the start state,
// joins its segments continuously (position to acceleration, yaw and joints to their rates),
// keeps the limits, reaches the goal and passes the exact audit; on a corridor short enough
// for one NLP its arrival time stays close to that NLP's. Functional only: no timing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/scenes/scene_families.h"
#include "family_test_support.h"

using namespace am_planning;
namespace fam = am_planning::families;

namespace {

using am_planning::test::familyConfig;
using am_planning::test::generousPlannerConfig;

/// Largest jump of derivatives 0..k of p across its segment boundaries.
double largestJump(const PiecewisePolynomial& p, int k) {
  double worst = 0.0, t = 0.0;
  for (int i = 0; i + 1 < p.numSegments(); ++i) {
    const PolynomialSegment& a = p.segments()[i];
    const PolynomialSegment& b = p.segments()[i + 1];
    t += a.duration;
    for (int d = 0; d <= k; ++d)
      for (int r = 0; r < a.coeffs.rows(); ++r)
        worst = std::max(worst, std::abs(evaluatePolynomial(a.coeffs.row(r), a.duration, d) -
                                         evaluatePolynomial(b.coeffs.row(r), 0.0, d)));
  }
  return worst;
}

}  // namespace

TEST(WindowedSolve, LongSlalomIsOneContinuousAuditedTrajectory) {
  const fam::FamilyConfig fc = familyConfig();
  for (uint32_t seed : {7001u, 7002u}) {
    const fam::SceneInstance s = fam::makeSlalom(fc, seed, 7);
    const PlannerConfig pc = generousPlannerConfig();
    const PlanResult r = CoupledPlanner(fc.robot, pc).plan(s.request, *s.occupancy);
    ASSERT_TRUE(r.ok()) << s.label << ": " << toString(r.status) << ": " << r.reason;
    EXPECT_GT(r.stats.segments, pc.window_segments);
    EXPECT_GE(r.stats.windows, 3) << "a corridor of " << r.stats.segments << " polyhedra is solved in windows";
    EXPECT_EQ(r.trajectory.position.numSegments(), r.stats.segments);
    // Continuity at every join (the windows' joins included): the bridge's guard demands it.
    EXPECT_LT(largestJump(r.trajectory.position, 2), 1e-6);
    EXPECT_LT(largestJump(r.trajectory.yaw, 1), 1e-6);
    EXPECT_LT(largestJump(r.trajectory.joints, 1), 1e-6);
    AuditGeometry geo;
    geo.boxes = s.map.boxes;  // the truth (the map's voxels only picture them: issue 19)
    ASSERT_TRUE(s.occupancy->exactGeometry());
    const TrajectoryAudit a = auditTrajectory(fc.robot, pc.limits, s.request, r.trajectory, geo, 0.005);
    EXPECT_TRUE(a.firstViolation(pc.audit).empty()) << a.firstViolation(pc.audit);
    EXPECT_EQ(a.box_collisions, 0);
    EXPECT_EQ(a.voxel_collisions, 0);
    EXPECT_TRUE(a.limitsWithin(0.01));
    EXPECT_LT(a.start_error, 1e-6);
    EXPECT_LT(a.ee_position_error, 1e-4);
    EXPECT_LT(a.end_rate, 1e-5);
  }
}

TEST(WindowedSolve, ArrivalTimeStaysNearTheSingleNlp) {
  const fam::FamilyConfig fc = familyConfig();
  const fam::SceneInstance s = fam::makeSlalom(fc, 7003u, 3);
  PlannerConfig one = generousPlannerConfig();
  one.window_segments = 0;
  const PlanResult single = CoupledPlanner(fc.robot, one).plan(s.request, *s.occupancy);
  ASSERT_TRUE(single.ok()) << single.reason;
  const PlannerConfig win = generousPlannerConfig();  // the shipped windows: 4 segments, 2 kept
  const PlanResult windowed = CoupledPlanner(fc.robot, win).plan(s.request, *s.occupancy);
  ASSERT_TRUE(windowed.ok()) << windowed.reason;
  EXPECT_EQ(single.stats.windows, 0);
  ASSERT_GT(single.stats.segments, win.window_segments);
  EXPECT_GE(windowed.stats.windows, 2);
  // Windows brake for their look-ahead and never see the whole corridor, so they cannot beat
  // the one NLP by much, nor should they lose much.
  EXPECT_GT(windowed.stats.arrival_time_s, 0.95 * single.stats.arrival_time_s);
  EXPECT_LT(windowed.stats.arrival_time_s, 1.25 * single.stats.arrival_time_s);
}
