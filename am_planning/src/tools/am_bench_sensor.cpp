// am_bench_sensor: the cost of one frame of the simulated onboard sensor (sim/depth_sensor.h)
// at its defaults (config/sensor.yaml's models: camera 160 x 120 rays, lidar 360 x 16), in
// the scenario worlds (boxes, yawed ones included) and in a .bt world (geb079.bt's voxels),
// from seeded poses inside each world's bounds at every yaw; and the cost of inserting each
// frame (ray insertion from the sensor origin, the mapping nodelet's OccupancyMap::insertCloud
// at 0.1 m, max_range = the sensor's) into a map that starts unknown and grows frame by frame.
// Prints one JSON object:
//   {"camera": {"<world>": {"frames", "rays", "hits_per_frame", "ms_p50", "ms_p95", "ms_max",
//                           "insert_ms_p50", "insert_ms_p95"}, ...}, "lidar": {...},
//    "target_ms": 10, "insert_target_ms": {"camera": 20, "lidar": 40}}
// Usage: am_bench_sensor --config-dir DIR [--geb079 FILE.bt] [--frames N] [--seed S]
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/occupancy_map.h"
#include "am_planning/sim/depth_sensor.h"
#include "tool_json.h"

namespace {

using am_planning::DepthSensor;
using am_planning::DepthSensorConfig;
using am_planning::SimulatedWorld;
using am_planning::tools::jnum;
using am_planning::tools::jstr;
using am_planning::tools::quantile;

struct Options {
  std::string config_dir;
  std::string geb079;
  int frames{200};
  unsigned seed{1};
};

int usage(const std::string& why) {
  std::cerr << "am_bench_sensor: " << why
            << "\nusage: am_bench_sensor --config-dir DIR [--geb079 FILE.bt] [--frames N] [--seed S]\n";
  return 2;
}

bool parse(int argc, char** argv, Options* o, std::string* why) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      *why = a + " needs a value";
      return false;
    }
    const std::string v = argv[++i];
    if (a == "--config-dir") o->config_dir = v;
    else if (a == "--geb079") o->geb079 = v;
    else if (a == "--frames") o->frames = std::atoi(v.c_str());
    else if (a == "--seed") o->seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else {
      *why = "unknown argument '" + a + "'";
      return false;
    }
  }
  if (o->config_dir.empty()) *why = "--config-dir is required";
  else if (o->frames < 1) *why = "--frames must be >= 1";
  return why->empty();
}

struct World {
  std::string name;
  SimulatedWorld world;
  Eigen::Vector3d lo, hi;              ///< m, where the poses are drawn
  Eigen::Vector3d map_min, map_max;    ///< m, bounds of the map the frames are inserted into
};

std::vector<World> loadWorlds(const Options& o) {
  std::vector<World> worlds;
  for (const char* name : {"s1", "s2a", "s2b", "window"}) {
    const am_mapping::MapSpec spec =
        am_mapping::io::loadMapSpecFromScenario(o.config_dir + "/scenarios/" + std::string(name) + ".yaml");
    worlds.push_back({name, SimulatedWorld::fromSpec(spec), spec.bounds_min, spec.bounds_max, spec.bounds_min,
                      spec.bounds_max});
  }
  if (!o.geb079.empty()) {
    am_mapping::MapSpec spec;
    spec.octomap_file = o.geb079;
    const auto bt = am_mapping::OccupancyMap::loadBt(o.geb079);
    World w{"geb079", SimulatedWorld::fromSpec(spec), Eigen::Vector3d(-3, -3, 0.8), Eigen::Vector3d(3, 3, 1.6),
            bt->boundsMin(), bt->boundsMax()};
    worlds.push_back(std::move(w));
  }
  return worlds;
}

/// Frames from seeded poses (position in the world's box, any yaw, level): their timing.
std::string benchWorld(const DepthSensorConfig& config, const World& w, const Options& o) {
  DepthSensor sensor(config, o.seed);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  am_mapping::OccupancyMap map(w.map_min, w.map_max, 0.1);
  am_mapping::CloudInsertConfig insert;
  insert.max_range = config.max_range;
  std::vector<double> ms, insert_ms;
  std::vector<Eigen::Vector3d> points_W;
  double hits = 0.0;
  for (int f = 0; f < o.frames; ++f) {
    Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) T_W_S.translation()(i) = w.lo(i) + u(rng) * (w.hi(i) - w.lo(i));
    T_W_S.linear() = Eigen::AngleAxisd(2.0 * M_PI * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto t0 = std::chrono::steady_clock::now();
    const auto frame = sensor.scan(T_W_S, w.world);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    hits += frame.hits;
    points_W.clear();
    for (const auto& p : frame.points) points_W.push_back(T_W_S * p.cast<double>());
    const auto t1 = std::chrono::steady_clock::now();
    map.insertCloud(points_W, T_W_S.translation(), insert);
    insert_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
  }
  return "{\"frames\": " + std::to_string(o.frames) + ", \"rays\": " + std::to_string(sensor.directions().size()) +
         ", \"hits_per_frame\": " + jnum(hits / o.frames) + ", \"ms_p50\": " + jnum(quantile(ms, 0.5)) +
         ", \"ms_p95\": " + jnum(quantile(ms, 0.95)) + ", \"ms_max\": " + jnum(quantile(ms, 1.0)) +
         ", \"insert_ms_p50\": " + jnum(quantile(insert_ms, 0.5)) + ", \"insert_ms_p95\": " + jnum(quantile(insert_ms, 0.95)) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string why;
  if (!parse(argc, argv, &o, &why)) return usage(why);
  std::vector<World> worlds;
  try {
    worlds = loadWorlds(o);
  } catch (const std::exception& e) {
    std::cerr << "am_bench_sensor: " << e.what() << "\n";
    return 2;
  }
  std::cout << "{";
  const std::pair<const char*, DepthSensorConfig> models[] = {{"camera", DepthSensorConfig::camera()},
                                                              {"lidar", DepthSensorConfig::lidar()}};
  for (size_t m = 0; m < 2; ++m) {
    std::cout << (m ? ", " : "") << jstr(models[m].first) << ": {";
    for (size_t i = 0; i < worlds.size(); ++i)
      std::cout << (i ? ", " : "") << jstr(worlds[i].name) << ": " << benchWorld(models[m].second, worlds[i], o);
    std::cout << "}";
  }
  std::cout << ", \"target_ms\": 10, \"insert_target_ms\": {\"camera\": 20, \"lidar\": 40}}\n";
  return 0;
}
