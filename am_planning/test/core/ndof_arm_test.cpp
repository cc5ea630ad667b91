// Arms of N joints from their URDFs (issue 22): config/arms' 3-DoF planar arm, the 2-DoF arm with a
// wrist roll and the 5-DoF arm reach the S2-A goal pose and a recess goal through the whole
// planner: the end effector within 1 mm and 0.5 deg, every joint within its limits and the whole
// hull (body, every joint origin, the end effector; convex, so its vertices) inside one corridor
// polyhedron at every 1 ms sample, and the exact audit against the boxes passing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "am_mapping/occupancy_map.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/io/urdf_chain.h"
#include "am_planning/planner/planner.h"
#include "am_planning/safety/trajectory_audit.h"
#include "am_planning/scenes/scene_families.h"

using namespace am_planning;

namespace {

struct ArmScene {
  std::string arm;    ///< config/arms/<arm>.urdf
  std::string scene;  ///< config/scenarios/arms/<scene>_<arm>.yaml
  int dof;
};

std::string armFile(const std::string& arm) { return std::string(AM_CONFIG_DIR) + "/arms/" + arm + ".urdf"; }

io::Scenario armScenario(const ArmScene& p) {
  const io::UrdfChainResult chain = io::armChainFromUrdfFile(armFile(p.arm), "base_link", "end_effector");
  EXPECT_TRUE(chain.ok()) << chain.error;
  io::Scenario sc =
      io::loadScenario(std::string(AM_CONFIG_DIR) + "/scenarios/arms/" + p.scene + "_" + p.arm + ".yaml", chain.chain);
  // Generous wall-clock caps: the outcome must not depend on the machine's load.
  sc.planner.max_solve_time_s = 60.0;
  sc.planner.corridor.jps_time_limit_s = 60.0;
  return sc;
}

/// Whether one polyhedron of the corridor holds every point (m; 1e-6 m of rounding).
bool oneCorridorPolyhedronHolds(const am_mapping::CorridorResult& corridor, const std::vector<Eigen::Vector3d>& points) {
  for (const am_mapping::Polyhedron& poly : corridor.polyhedra) {
    bool all = true;
    for (const Eigen::Vector3d& p : points) all = all && ((poly.A * p - poly.b).array() <= 1e-6).all();
    if (all) return true;
  }
  return false;
}

class NdofArm : public ::testing::TestWithParam<ArmScene> {};

TEST_P(NdofArm, ReachesTheGoalPoseWithinLimitsInsideTheCorridor) {
  const io::Scenario sc = armScenario(GetParam());
  ASSERT_EQ(sc.robot.dof(), GetParam().dof);
  ASSERT_FALSE(asPitchPitch(sc.robot.arm)) << "the closed form would be used, not the N-joint path";
  const auto map = am_mapping::OccupancyMap::fromSpec(sc.map);
  const PlanResult res = CoupledPlanner(sc.robot, sc.planner).plan(sc.request, *map);
  ASSERT_TRUE(res.ok()) << res.reason;
  const CoupledTrajectory& tr = res.trajectory;
  ASSERT_EQ(tr.joints.dimension(), GetParam().dof);

  const TrajectoryAudit a = auditTrajectory(sc.robot, sc.planner.limits, sc.request, tr, sc.map.boxes, 1e-3);
  EXPECT_EQ(a.firstViolation(), "");
  EXPECT_EQ(a.box_collisions, 0) << "first at t = " << a.first_collision_t;
  EXPECT_LT(a.ee_position_error, 1e-3);
  EXPECT_LT(a.ee_direction_error_deg, 0.5);

  const JointVector lo = sc.robot.jointMin(), hi = sc.robot.jointMax();
  const int steps = static_cast<int>(std::ceil(tr.duration() / 1e-3));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(tr.duration(), k * 1e-3);
    const CoupledState s = tr.sample(sc.robot, t);
    for (int j = 0; j < sc.robot.dof(); ++j) {
      ASSERT_GE(s.joints(j), lo(j) - 1e-9) << "joint " << j + 1 << " at t " << t;
      ASSERT_LE(s.joints(j), hi(j) + 1e-9) << "joint " << j + 1 << " at t " << t;
    }
    std::vector<Eigen::Vector3d> hull;
    for (const Eigen::Vector3d& v : robotHullVerticesBody(sc.robot, s.joints)) hull.push_back(s.position + s.R_W_B * v);
    ASSERT_EQ(hull.size(), sc.robot.body_vertices.size() + GetParam().dof + 1);
    ASSERT_TRUE(oneCorridorPolyhedronHolds(res.corridor, hull)) << "hull outside the corridor at t " << t;
  }
  const CoupledState end = tr.sample(sc.robot, tr.duration());
  EXPECT_LT((end.ee_position - sc.request.goal.position).norm(), 1e-3);
  const double angle = std::acos(std::clamp(end.ee_direction.dot(sc.request.goal.direction), -1.0, 1.0));
  EXPECT_LT(angle * 180.0 / M_PI, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Arms, NdofArm,
                         ::testing::Values(ArmScene{"planar3", "s2a", 3}, ArmScene{"planar3", "recess", 3},
                                           ArmScene{"wrist3", "s2a", 3}, ArmScene{"wrist3", "recess", 3},
                                           ArmScene{"arm5", "s2a", 5}, ArmScene{"arm5", "recess", 5}),
                         [](const ::testing::TestParamInfo<ArmScene>& info) {
                           return info.param.arm + "_" + info.param.scene;
                         });

// The window and recess families made for the 5-DoF arm's hull (its carry pose and straight-out
// pose): each instance's known motion is free for that hull, and the planner solves it, the exact
// audit against the boxes passing.
TEST(NdofArm, FamiliesAreMadeForTheArmAndSolved) {
  const io::UrdfChainResult five = io::armChainFromUrdfFile(armFile("arm5"), "base_link", "end_effector");
  ASSERT_TRUE(five.ok()) << five.error;
  families::FamilyConfig fc;
  fc.robot.arm = five.chain;
  fc.carry_joints = jointVector({0.0, 0.6, -0.9, 0.0, 0.0});
  fc.straight_arm = jointVector({0.0, 1.0, -1.0, 0.0, 0.0});
  PlannerConfig pc;
  pc.limits.joint_rate_max = JointVector::Constant(5, 0.2);
  pc.max_solve_time_s = 60.0;
  pc.corridor.jps_time_limit_s = 60.0;
  for (const families::SceneInstance& s : {families::makeWindow(fc, 3, 0.5), families::makeRecess(fc, 5, false)}) {
    SCOPED_TRACE(s.family + " " + s.label);
    ASSERT_EQ(s.request.start.joints.size(), 5);
    const PlanResult res = CoupledPlanner(fc.robot, pc).plan(s.request, *s.occupancy);
    ASSERT_TRUE(res.ok()) << res.reason;
    const TrajectoryAudit a = auditTrajectory(fc.robot, pc.limits, s.request, res.trajectory, s.map.boxes, 1e-3);
    EXPECT_EQ(a.firstViolation(), "");
    EXPECT_EQ(a.box_collisions, 0);
    EXPECT_LT(a.ee_position_error, 1e-3);
  }
}

// A scenario whose start.joints or limits.joint_rate_max do not have one entry per joint of the
// arm is refused, naming the key.
TEST(NdofArm, ScenarioSizesMustMatchTheArm) {
  const io::UrdfChainResult five = io::armChainFromUrdfFile(armFile("arm5"), "base_link", "end_effector");
  ASSERT_TRUE(five.ok()) << five.error;
  try {
    io::loadScenario(std::string(AM_CONFIG_DIR) + "/scenarios/arms/s2a_planar3.yaml", five.chain);
    ADD_FAILURE() << "a 3-joint start for a 5-joint arm was accepted";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("start.joints"), std::string::npos) << e.what();
  }
  try {
    io::loadScenario(std::string(AM_CONFIG_DIR) + "/scenarios/arms/s2a_arm5.yaml");  // the 2-joint robot.yaml arm
    ADD_FAILURE() << "a 5-joint start for the 2-joint arm was accepted";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("start.joints"), std::string::npos) << e.what();
  }
}

}  // namespace
