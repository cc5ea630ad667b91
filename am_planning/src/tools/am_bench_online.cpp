// am_bench_online: flights from an empty map with the simulated camera and lidar (issue 18 §7).
//   am_bench_online [--config-dir DIR] [--worlds N] [--seed S] [--sensor camera|lidar|both]
//                   [--families K] [--threads K] [--max-sim S] [--json FILE]
//                   [--flights-json FILE] [--snapshot WORLD] [--snapshot-json FILE] [--verbose]
//                   [--lidar-mount x,y,z,roll,pitch,yaw] [--bubble R] [--scenario FILE]...
// Per world (N seeded random worlds of am_bench_random_worlds' kind, seeds S.., plus K each of
// the window, recess and slalom families of am_bench_families): the known-map baseline (one
// plan on the true map, flown whole) and, per sensor, the online flight of online_flight.h /
// online_run.h: the map starts unknown except a free bubble at the start (--bubble, 1.0 m as
// stack.launch sets it with sensing; OccupancyMap::markFreeSphere as the mapping nodelet), the sensor at its
// mount (config/sensor.yaml) scans at its rate, RecedingHorizon (config/planning.yaml online/)
// replans, the bridge's sampler streams the committed trajectories to the simulator. Prints one
// line per sensor; --json writes {"camera": SUMMARY, "lidar": SUMMARY, "targets", ...} (keys in
// tools/bench.d/48-online.sh), --flights-json every flight, --snapshot-json three map
// snapshots of the flight of world WORLD with the first sensor; --lidar-mount replaces the lidar's
// mount of sensor.yaml (m, rad), for what-ifs; --scenario adds a scenario file's map and request
// (family "scenario"; repeatable); --verbose prints every replan. Exit 2 on bad arguments.
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/scenes/random_world.h"
#include "am_planning/scenes/scene_families.h"
#include "online_report.h"
#include "online_run.h"
#include "tool_paths.h"

using namespace am_planning;
using namespace am_planning::tools;
namespace fam = am_planning::families;

namespace {

struct Options {
  std::string config_dir, json, flights_json, snapshot, snapshot_json;
  std::string sensor{"both"};
  std::vector<std::string> scenarios;  ///< --scenario FILE (repeatable): scenario files flown too, family "scenario"
  std::vector<double> lidar_mount;  ///< --lidar-mount x,y,z,roll,pitch,yaw (m, rad): replaces sensor.yaml's
  int worlds{100}, families{4}, threads{2};
  uint32_t seed{1};
  double max_sim{60.0};
  double bubble{1.0};
  bool verbose{false};
};

int usage(const std::string& why) {
  std::cerr << "am_bench_online: " << why
            << "\nusage: am_bench_online [--config-dir DIR] [--worlds N] [--seed S] [--sensor camera|lidar|both] "
               "[--families K] [--threads K] [--max-sim S] [--json FILE] [--flights-json FILE] [--snapshot WORLD] "
               "[--snapshot-json FILE] [--lidar-mount x,y,z,r,p,y] [--bubble R] [--scenario FILE]... [--verbose]\n";
  return 2;
}

std::vector<double> numbers(const std::string& csv) {
  std::vector<double> v;
  std::stringstream in(csv);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::atof(item.c_str()));
  return v;
}

Eigen::Isometry3d mountPose(const std::vector<double>& xyz, const std::vector<double>& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(xyz.at(0), xyz.at(1), xyz.at(2));
  T.linear() = (Eigen::AngleAxisd(rpy.at(2), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.at(1), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(rpy.at(0), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

bool parse(int argc, char** argv, Options* o, std::string* why) {
  o->config_dir = defaultRepoDir() + "/config";
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--verbose") {
      o->verbose = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) return *why = a + " needs a value", false;
    const std::string v = argv[i + 1];
    if (a == "--config-dir") o->config_dir = v;
    else if (a == "--worlds") o->worlds = std::atoi(v.c_str());
    else if (a == "--seed") o->seed = static_cast<uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    else if (a == "--sensor") o->sensor = v;
    else if (a == "--families") o->families = std::atoi(v.c_str());
    else if (a == "--threads" || a == "--jobs") o->threads = std::atoi(v.c_str());
    else if (a == "--max-sim") o->max_sim = std::atof(v.c_str());
    else if (a == "--bubble") o->bubble = std::atof(v.c_str());
    else if (a == "--json") o->json = v;
    else if (a == "--flights-json") o->flights_json = v;
    else if (a == "--snapshot") o->snapshot = v;
    else if (a == "--snapshot-json") o->snapshot_json = v;
    else if (a == "--lidar-mount") o->lidar_mount = numbers(v);
    else if (a == "--scenario") o->scenarios.push_back(v);
    else return *why = "unknown argument '" + a + "'", false;
  }
  if (o->sensor != "camera" && o->sensor != "lidar" && o->sensor != "both") *why = "--sensor must be camera, lidar or both";
  else if (o->worlds < 0 || o->families < 0) *why = "--worlds and --families must be >= 0";
  else if (o->threads < 1) *why = "--threads must be >= 1";
  else if (!(o->max_sim > 0.0)) *why = "--max-sim must be > 0";
  else if (!(o->bubble >= 0.0)) *why = "--bubble must be >= 0";
  else if (!o->lidar_mount.empty() && o->lidar_mount.size() != 6) *why = "--lidar-mount needs x,y,z,roll,pitch,yaw";
  return why->empty();
}

template <typename T>
void opt(const YAML::Node& n, const char* key, T* v) {
  if (n && n[key]) *v = n[key].as<T>();
}

/// One model of config/sensor.yaml (fields of DepthSensorConfig, the mount).
SensorSetup loadSensor(const YAML::Node& root, const std::string& name) {
  SensorSetup s;
  s.name = name;
  s.config = name == "camera" ? DepthSensorConfig::camera() : DepthSensorConfig::lidar();
  const YAML::Node n = root[name];
  const double deg = M_PI / 180.0;
  double h = s.config.h_fov_rad / deg, v = s.config.v_fov_rad / deg, lo = s.config.v_min_rad / deg,
         hi = s.config.v_max_rad / deg;
  opt(n, "h_fov_deg", &h);
  opt(n, "v_fov_deg", &v);
  opt(n, "v_min_deg", &lo);
  opt(n, "v_max_deg", &hi);
  s.config.h_fov_rad = h * deg, s.config.v_fov_rad = v * deg, s.config.v_min_rad = lo * deg, s.config.v_max_rad = hi * deg;
  opt(n, "h_rays", &s.config.h_rays);
  opt(n, "v_rays", &s.config.v_rays);
  opt(n, "min_range", &s.config.min_range);
  opt(n, "max_range", &s.config.max_range);
  opt(n, "rate_hz", &s.config.rate_hz);
  opt(n, "range_noise_std", &s.config.range_noise_std);
  opt(n, "no_return_range", &s.config.no_return_range);
  if (n && n["mount"])
    s.T_B_S = mountPose(n["mount"]["xyz"].as<std::vector<double>>(), n["mount"]["rpy"].as<std::vector<double>>());
  const std::string why = s.config.validate();
  if (!why.empty()) throw std::runtime_error("sensor.yaml " + name + ": " + why);
  return s;
}

/// The flight configuration from config/{robot,planning,bridge,mapping}.yaml.
FlightConfig loadFlightConfig(const Options& o) {
  FlightConfig c;
  c.robot = io::loadRobotConfig(o.config_dir + "/robot.yaml");
  c.max_sim_s = o.max_sim;
  c.verbose = o.verbose;
  const YAML::Node plan = YAML::LoadFile(o.config_dir + "/planning.yaml");
  const YAML::Node on = plan["online"];
  opt(on, "replan_period", &c.horizon.replan_period_s);
  opt(on, "lead_time", &c.horizon.lead_time_s);
  opt(on, "stall_timeout", &c.horizon.stall_timeout_s);
  opt(on, "progress", &c.horizon.progress_m);
  opt(on, "approach_timeout", &c.horizon.approach_timeout_s);
  opt(on, "near_unknown_radius", &c.horizon.near_unknown_radius_m);
  opt(on, "near_keep_goal", &c.horizon.near_keep_goal_m);
  opt(on, "max_solve_time", &c.horizon.max_solve_time_s);
  opt(on, "rest_max_solve_time", &c.horizon.rest_max_solve_time_s);
  opt(on, "heading_weight", &c.horizon.heading_weight);
  opt(on, "look_turns", &c.horizon.look_turns);
  opt(on, "keep_route", &c.horizon.keep_route_m);
  opt(on, "look_min_turn", &c.horizon.look_min_turn_rad);
  opt(on, "look_view_margin", &c.horizon.look_view_margin_rad);
  opt(on, "look_back_max", &c.horizon.look_back_max_m);
  opt(on, "plan_keeps_commit_margin", &c.horizon.plan_keeps_commit_margin);
  opt(on, "arrive_tolerance", &c.horizon.arrive_tolerance_m);
  opt(on, "arrive_direction_tolerance", &c.horizon.arrive_direction_tol_rad);  // the view: per sensor (online_run.h)
  opt(on, "goal_occupied_confirmations", &c.horizon.goal_occupied_confirmations);
  opt(on, "commit_dt", &c.horizon.commit.dt_s);
  opt(on, "commit_margin", &c.horizon.commit.margin_m);
  opt(on, "commit_escape", &c.horizon.commit.escape_s);
  opt(on, "commit_step", &c.horizon.commit.step_s);
  opt(plan, "reference_tolerance", &c.reference_tolerance_m);
  opt(on, "plan_margin", &c.horizon.plan_margin_m);
  const YAML::Node act = plan["action"];
  opt(act, "position_tolerance", &c.ee_tolerance_m);
  opt(act, "settle_window", &c.settle_window_s);
  opt(act, "settle_motion", &c.settle_motion_m);
  opt(act, "settle_timeout", &c.settle_timeout_s);
  const std::string why = c.horizon.validate();
  if (!why.empty()) throw std::runtime_error("planning.yaml online/: " + why);
  const YAML::Node bridge = YAML::LoadFile(o.config_dir + "/bridge.yaml");
  opt(bridge, "rate_hz", &c.bridge_rate_hz);
  opt(bridge, "arm_points", &c.arm_points);
  const YAML::Node mapping = YAML::LoadFile(o.config_dir + "/mapping.yaml");
  opt(mapping, "resolution", &c.map_resolution_m);
  // free_bubble_radius: mapping.yaml's 0 is for sensing none; stack.launch sets 1.0 m with a sensor (--bubble).
  c.bubble_radius_m = o.bubble;
  c.sim.robot = c.robot;
  return c;
}

World fromScene(const fam::SceneInstance& s) {
  World w;
  w.name = s.family + "_" + std::to_string(s.seed);
  w.family = s.family;
  w.seed = s.seed;
  w.map = s.map;
  w.request = s.request;
  return w;
}

/// N valid random worlds from seed S on, then K windows, K recesses and K slaloms, then the
/// scenario files (their map and request; the robot and limits are config/'s).
std::vector<World> makeWorlds(const Options& o, const RobotConfig& robot) {
  std::vector<World> worlds;
  for (uint32_t s = o.seed; static_cast<int>(worlds.size()) < o.worlds && s < o.seed + 10u * o.worlds + 10u; ++s) {
    const RandomWorld r = makeRandomWorld(s, robot);
    if (!r.valid) continue;
    worlds.push_back({"random_" + std::to_string(s), "random", s, r.map, r.request});
  }
  fam::FamilyConfig fc;
  fc.robot = robot;
  const int k = o.families;
  for (int i = 0; i < k; ++i) worlds.push_back(fromScene(fam::makeWindow(fc, 1000 + i, k > 1 ? double(i) / (k - 1) : 0.0)));
  for (int i = 0; i < k; ++i) worlds.push_back(fromScene(fam::makeRecess(fc, 2000 + i, i % 2 == 1)));
  for (int i = 0; i < k; ++i) worlds.push_back(fromScene(fam::makeSlalom(fc, 3000 + i, 1 + i % 4)));
  for (const std::string& file : o.scenarios) {
    const io::Scenario sc = io::loadScenario(file);
    worlds.push_back({sc.name, "scenario", 0u, sc.map, sc.request});
  }
  return worlds;
}

/// Every flight: job j < W is world j's known-map flight, then world x sensor online flights.
struct Bench {
  const FlightConfig& cfg;
  const std::vector<World>& worlds;
  const std::vector<SensorSetup>& sensors;
  std::string snapshot;
  std::vector<FlightRecord> known;
  std::vector<std::vector<Flown>> flown;  ///< [sensor][world]

  void run(int threads) {
    const size_t W = worlds.size(), S = sensors.size();
    known.assign(W, FlightRecord());
    flown.assign(S, std::vector<Flown>(W));
    std::atomic<size_t> next{0};
    auto work = [&]() {
      for (size_t j = next++; j < W * (S + 1); j = next++) {
        // Interleaved: world i's flights are neighbours, so long worlds spread over the threads.
        const size_t i = j / (S + 1), k = j % (S + 1);
        FlightConfig c = cfg;
        if (k == 0) {
          known[i] = flyKnownMap(c, worlds[i]);
          continue;
        }
        Flown& f = flown[k - 1][i];
        f.world = &worlds[i];
        f.known = &known[i];
        OnlineRun run(c, sensors[k - 1], worlds[i], k == 1 && worlds[i].name == snapshot);
        f.online = run.fly();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
};

bool writeFile(const std::string& path, const std::string& text) {
  if (path.empty()) return true;
  std::ofstream f(path);
  f << text << "\n";
  if (!f) std::cerr << "am_bench_online: cannot write " << path << "\n";
  return static_cast<bool>(f);
}

const char* kTargets =
    "{\"success_rate_min\": 95, \"contacts\": 0, \"committed_into_unknown\": 0, \"replan_ms_p95_max\": 50, "
    "\"insert_ms_p95_max\": {\"camera\": 20, \"lidar\": 40}, \"sensor_ms_p95_max\": 10, \"t_ratio_median_max\": 1.5, "
    "\"t_ratio_median_applies_to\": \"lidar; camera within 45 deg of the goal direction\"}";

/// The outputs; false when a file cannot be written.
bool report(const Options& o, const FlightConfig& cfg, const Bench& b, double wall_s) {
  std::ostringstream js, flights;
  js << "{\"worlds\": " << b.worlds.size() << ", \"lidar_mount\": " << jstr(o.lidar_mount.empty() ? "sensor.yaml" : "--lidar-mount") << ", \"random_worlds\": " << o.worlds << ", \"families_each\": " << o.families
     << ", \"seed\": " << o.seed << ", \"threads\": " << o.threads << ", \"max_sim_s\": " << jnum(o.max_sim)
     << ", \"bubble_radius_m\": " << jnum(cfg.bubble_radius_m) << ", \"wall_s\": " << jnum(wall_s);
  flights << "[";
  for (size_t s = 0; s < b.sensors.size(); ++s) {
    const std::string& name = b.sensors[s].name;
    js << ", " << jstr(name) << ": " << sensorSummary(b.flown[s]);
    for (size_t i = 0; i < b.flown[s].size(); ++i)
      flights << (s || i ? ",\n " : "") << flightJson(b.flown[s][i], name);
    for (const Flown& f : b.flown[s])
      if (s == 0 && f.world->name == o.snapshot && !writeFile(o.snapshot_json, snapshotJson(f, name))) return false;
  }
  int known_ok = 0;
  for (const auto& k : b.known) known_ok += k.success ? 1 : 0;
  js << ", \"known_map\": {\"worlds\": " << b.known.size() << ", \"solved\": " << known_ok << "}, \"targets\": " << kTargets
     << "}";
  flights << "]";
  std::cout << js.str() << "\n";
  return writeFile(o.json, js.str()) && writeFile(o.flights_json, flights.str());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string why;
  if (!parse(argc, argv, &o, &why)) return usage(why);
  FlightConfig cfg;
  std::vector<World> worlds;
  std::vector<SensorSetup> sensors;
  try {
    cfg = loadFlightConfig(o);
    const YAML::Node sy = YAML::LoadFile(o.config_dir + "/sensor.yaml");
    for (const char* name : {"camera", "lidar"})
      if (o.sensor == "both" || o.sensor == name) sensors.push_back(loadSensor(sy, name));
    if (!o.lidar_mount.empty() && sensors.back().name == "lidar")
      sensors.back().T_B_S = mountPose({o.lidar_mount.begin(), o.lidar_mount.begin() + 3},
                                       {o.lidar_mount.begin() + 3, o.lidar_mount.end()});
    worlds = makeWorlds(o, cfg.robot);
  } catch (const std::exception& e) {
    std::cerr << "am_bench_online: " << e.what() << "\n";
    return 2;
  }
  const auto wall = std::chrono::steady_clock::now();
  Bench bench{cfg, worlds, sensors, o.snapshot, {}, {}};
  bench.run(o.threads);
  return report(o, cfg, bench, wallMs(wall) / 1000.0) ? 0 : 2;
}
