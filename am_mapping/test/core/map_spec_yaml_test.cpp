#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "am_mapping/corridor_builder.h"
#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/occupancy_map.h"

using namespace am_mapping;

TEST(MapSpecYaml, ShippedScenariosParseAndGiveCorridors) {
  const std::string dir = std::string(AM_CONFIG_DIR) + "/scenarios/";
  const MapSpec s1 = io::loadMapSpecFromScenario(dir + "s1.yaml");
  ASSERT_EQ(s1.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(s1.resolution, 0.1);
  EXPECT_DOUBLE_EQ(s1.bounds_min.y(), -3.5);
  const MapSpec s2 = io::loadMapSpecFromScenario(dir + "s2a.yaml");
  ASSERT_EQ(s2.boxes.size(), 4u);
  EXPECT_DOUBLE_EQ(s2.boxes[0].yaw, 0.3);
  // The REFERENCE.md section 3 start -> body-goal corridors exist on both maps.
  const CorridorBuilder builder{CorridorConfig{}};
  CorridorRequest r1;
  r1.start = {-1.0, 0.0, 0.6};
  r1.goal = {1.2, 0.0, 1.4};
  EXPECT_TRUE(builder.build(*OccupancyMap::fromSpec(s1), r1).ok());
  CorridorRequest r2;
  r2.start = {1.2, 2.4, 0.6};
  r2.goal = {-1.6, -1.6, 1.2};
  EXPECT_TRUE(builder.build(*OccupancyMap::fromSpec(s2), r2).ok());
}

TEST(MapSpecYaml, BadInputNamesKeyAndValue) {
  auto parse = [](const std::string& text) { return io::parseMapSpec(YAML::Load(text), "x.yaml", "/base"); };
  EXPECT_NO_THROW(parse("{bounds: {min: [0, 0, 0], max: [1, 1, 1]}}"));
  try {
    parse("{bounds: {min: [0, 0, 0], max: [1, 1, 1]}, colour: red}");
    FAIL() << "unknown key accepted";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("map.colour"), std::string::npos) << e.what();
  }
  try {
    parse("{bounds: {min: [0, 0, 0], max: [1, 1, 1]}, resolution: fine}");
    FAIL() << "non-number accepted";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'fine'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse("{bounds: {min: [0, 0, 0], max: [1, 1, 1]}, boxes: [{min: [1, 0, 0], max: [0, 1, 1]}]}"),
               io::ScenarioError);
  EXPECT_THROW(parse("{resolution: 0.1}"), io::ScenarioError);
  EXPECT_EQ(parse("{bounds: {min: [0, 0, 0], max: [1, 1, 1]}, octomap: m.bt}").octomap_file, "/base/m.bt");
  EXPECT_THROW(io::loadMapSpecFromScenario("/nonexistent.yaml"), io::ScenarioError);
}

TEST(MapSpecYaml, OctomapFileIsResampledIntoTheSpec) {
  // A .bt at 0.05 m merged into a 0.1 m map with boxes: every fine voxel's centre cell is set.
  OccupancyMap fine({-1, -1, -1}, {1, 1, 1}, 0.05);
  fine.addBox({{0.0, 0.0, 0.0}, {0.3, 0.2, 0.1}, 0.0});
  const std::string bt = "/tmp/am_mapping_resample_" + std::to_string(::getpid()) + ".bt";
  ASSERT_TRUE(fine.saveBt(bt));
  MapSpec spec;
  spec.bounds_min = {-1, -1, -1};
  spec.bounds_max = {1, 1, 1};
  spec.resolution = 0.1;
  spec.boxes.push_back({{-0.5, -0.5, -0.5}, {-0.3, -0.3, -0.3}, 0.0});
  spec.octomap_file = bt;
  const auto map = OccupancyMap::fromSpec(spec);
  std::remove(bt.c_str());
  EXPECT_EQ(map->numOccupied(), 8u + 3u * 2u * 1u);
  EXPECT_TRUE(map->isOccupied({0.15, 0.15, 0.05}));
  EXPECT_TRUE(map->isOccupied({-0.4, -0.4, -0.4}));
  spec.octomap_file = "/nonexistent.bt";
  EXPECT_THROW(OccupancyMap::fromSpec(spec), std::runtime_error);
}
