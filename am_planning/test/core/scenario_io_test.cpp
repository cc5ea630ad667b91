// Scenario and robot.yaml readers: the shipped files parse to REFERENCE.md's numbers; an unknown
// key or a bad value is an error naming the file, the key and the value.
#include <gtest/gtest.h>

#include <fstream>
#include <optional>

#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"

using namespace am_planning;

namespace {
std::string cfg(const std::string& rel) { return std::string(AM_CONFIG_DIR) + "/" + rel; }

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& path) {
  try {
    io::loadScenario(path);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(
map:
  bounds: {min: [-2.5, -3.5, -0.5], max: [2.5, 3.5, 3.0]}
start: {position: [-1.0, 0.0, 0.6], yaw: 0.0, joints: [0.6, -0.9]}
goal:
  ee_position: [1.6, 0.0, 1.2]
)";
}  // namespace

TEST(ScenarioIo, ShippedRobotMatchesReference) {
  const RobotConfig r = io::loadRobotConfig(cfg("robot.yaml"));
  const std::optional<PitchPitchArm> arm = asPitchPitch(r.arm);
  ASSERT_TRUE(arm);
  EXPECT_DOUBLE_EQ(arm->shoulder_offset, 0.09);
  EXPECT_DOUBLE_EQ(arm->link1_length, 0.23);
  EXPECT_DOUBLE_EQ(arm->link2_length, 0.27);
  EXPECT_EQ(r.body_vertices.size(), 4u);
  EXPECT_DOUBLE_EQ(r.jointMin()(0), 0.40);
  EXPECT_DOUBLE_EQ(r.jointMax()(1), 1.57);
  EXPECT_DOUBLE_EQ(r.multirotor_mass, 2.58);
}

TEST(ScenarioIo, ShippedScenariosMatchReference) {
  const io::Scenario s1 = io::loadScenario(cfg("scenarios/s1.yaml"));
  EXPECT_EQ(s1.name, "s1");
  ASSERT_EQ(s1.map.boxes.size(), 1u);
  EXPECT_TRUE(s1.request.goal.position.isApprox(Eigen::Vector3d(1.6, 0.0, 1.2)));
  EXPECT_EQ(s1.request.goal.mode, DirectionMode::kNone);
  EXPECT_DOUBLE_EQ(s1.planner.limits.yaw_rate_max, 0.1);
  EXPECT_DOUBLE_EQ(s1.planner.weights.time, 1.0);
  const io::Scenario a = io::loadScenario(cfg("scenarios/s2a.yaml"));
  ASSERT_EQ(a.map.boxes.size(), 4u);
  EXPECT_DOUBLE_EQ(a.map.boxes[0].yaw, 0.3);
  EXPECT_EQ(a.request.goal.mode, DirectionMode::kFixed);
  EXPECT_TRUE(a.request.goal.direction.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_DOUBLE_EQ(a.request.start.yaw, -1.57);
  const io::Scenario b = io::loadScenario(cfg("scenarios/s2b.yaml"));
  EXPECT_EQ(b.request.goal.mode, DirectionMode::kRange);
  EXPECT_DOUBLE_EQ(b.request.goal.direction_min(1), -0.9);
  EXPECT_DOUBLE_EQ(b.request.goal.direction_max(0), -0.4);
}

TEST(ScenarioIo, MinimalScenarioUsesDefaults) {
  const io::Scenario s = io::loadScenario(writeTemp("minimal.yaml", kMinimal));
  EXPECT_DOUBLE_EQ(s.planner.limits.v_max(0), 1.5);
  EXPECT_EQ(s.planner.envelope, Envelope::kPolyhedron);
  EXPECT_DOUBLE_EQ(s.robot.arm.T_last_tip.translation().x(), 0.27);  // link 2
}

TEST(ScenarioIo, ErrorsNameFileKeyAndValue) {
  struct Case {
    std::string extra, key, value;
  };
  const std::vector<Case> cases = {
      {"colour: blue\n", "colour", ""},
      {"limits: {v_max: [1.5, 1.5, fast]}\n", "limits.v_max[2]", "fast"},
      {"limits: {v_max: [1.5, 1.5]}\n", "limits.v_max", ""},
      {"limits: {jerk_max: 3}\n", "limits.jerk_max", ""},
      {"weights: [10, 10, 10, 0]\n", "weights[3]", "0"},
      {"planner: {envelope: cube}\n", "planner.envelope", "cube"},
      {"planner: {position_degree: 4}\n", "position_degree", "4"},
  };
  for (const auto& c : cases) {
    const std::string path = writeTemp("bad.yaml", std::string(kMinimal) + c.extra);
    const std::string e = errorOf(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << e;
    if (!c.value.empty()) {
      EXPECT_NE(e.find(c.value), std::string::npos) << e;
    }
  }
  std::string text = kMinimal;
  text.replace(text.find("joints: [0.6, -0.9]"), 19, "joints: [0.1, -0.9]");
  std::string e = errorOf(writeTemp("bad2.yaml", text));
  EXPECT_NE(e.find("start.joints[0]"), std::string::npos) << e;
  e = errorOf(writeTemp("bad3.yaml", std::string(kMinimal) + "  ee_direction: [0.0, -2.0, 0.0]\n"));
  EXPECT_NE(e.find("goal.ee_direction"), std::string::npos) << e;
  e = errorOf(writeTemp("bad4.yaml", std::string(kMinimal) + "  ee_direction: [0, -1, 0]\n  ee_direction_range: {min: [0,0,0], max: [1,1,1]}\n"));
  EXPECT_NE(e.find("ee_direction_range"), std::string::npos) << e;
  e = errorOf(writeTemp("bad5.yaml", std::string(kMinimal) + "robot: no_such_robot.yaml\n"));
  EXPECT_NE(e.find("no_such_robot.yaml"), std::string::npos) << e;
  EXPECT_NE(errorOf("/nonexistent/s.yaml").find("/nonexistent/s.yaml"), std::string::npos);
}

// The arm from a URDF named in the robot file (relative to it, or absolute), with another
// approach axis when asked; a refused URDF, a non-unit axis or both arm descriptions are errors.
TEST(ScenarioIo, RobotArmFromItsUrdf) {
  const std::string urdf = cfg("robot.urdf");
  const RobotConfig r = io::loadRobotConfig(writeTemp("robot_urdf.yaml", "urdf: " + urdf + "\napproach_axis: [0, 0, -1]\n"));
  EXPECT_EQ(r.dof(), 2);
  EXPECT_EQ(r.arm.approach_axis, Eigen::Vector3d(0, 0, -1));
  const auto errorOfRobot = [](const std::string& text) {
    try {
      io::loadRobotConfig(writeTemp("robot_urdf_bad.yaml", text));
    } catch (const io::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(errorOfRobot("urdf: " + urdf + "\napproach_axis: [0, 0, 2]\n").find("approach_axis"), std::string::npos);
  EXPECT_NE(errorOfRobot("urdf: " + urdf + "\ntip_link: gripper\n").find("no link 'gripper'"), std::string::npos);
  EXPECT_NE(errorOfRobot("urdf: " + urdf + "\nlink1_length: 0.2\n").find("pitch-pitch"), std::string::npos);
}

TEST(ScenarioIo, RobotErrorsNameKey) {
  const std::string path = writeTemp("robot_bad.yaml", "link1_length: -0.2\n");
  try {
    io::loadRobotConfig(path);
    FAIL() << "accepted a negative link length";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link1_length"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-0.2"), std::string::npos);
  }
  const std::string p2 = writeTemp("robot_bad2.yaml", "wheels: 4\n");
  EXPECT_THROW(io::loadRobotConfig(p2), io::ConfigError);
}
