// Prints the bounds of the map the mapping nodelet builds, as YAML, for parameters that must
// agree with it (the bridge's geofence):
//   am_map_bounds [--scenario FILE.yaml] [--map-file FILE.bt] [--mapping-config mapping.yaml] min|max
// The same order as the mapping nodelet: the scenario's map bounds, else the .bt's bounding
// box, else the empty map's bounds_min / bounds_max of the mapping config. Empty paths count
// as absent.
// Prints "[x, y, z]"; exit 2 (with the reason on stderr) on bad arguments or an unreadable file.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/occupancy_map.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: am_map_bounds [--scenario FILE.yaml] [--map-file FILE.bt] [--mapping-config mapping.yaml] "
               "min|max\n");
  return 2;
}

/// A list of 3 finite numbers under `key` of a YAML file; throws with the file and key.
Eigen::Vector3d vector3(const YAML::Node& root, const std::string& file, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n || !n.IsSequence() || n.size() != 3) throw std::runtime_error(file + ": " + key + " must be [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = n[i].as<double>();
  if (!v.allFinite()) throw std::runtime_error(file + ": " + key + " is not finite");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, map_file, which, mapping_config;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    if (a == "--scenario") {
      if (!value(&scenario)) return usage();
    } else if (a == "--map-file") {
      if (!value(&map_file)) return usage();
    } else if (a == "--mapping-config") {
      if (!value(&mapping_config)) return usage();
    } else if ((a == "min" || a == "max") && which.empty()) {
      which = a;
    } else {
      return usage();
    }
  }
  if (which.empty()) return usage();
  Eigen::Vector3d lo, hi;
  try {
    if (!scenario.empty()) {
      const am_mapping::MapSpec spec = am_mapping::io::loadMapSpecFromScenario(scenario);
      lo = spec.bounds_min;
      hi = spec.bounds_max;
    } else if (!map_file.empty()) {
      const auto map = am_mapping::OccupancyMap::loadBt(map_file);
      lo = map->boundsMin();
      hi = map->boundsMax();
    } else if (!mapping_config.empty()) {
      const YAML::Node root = YAML::LoadFile(mapping_config);
      lo = vector3(root, mapping_config, "bounds_min");
      hi = vector3(root, mapping_config, "bounds_max");
    } else {
      std::fprintf(stderr, "am_map_bounds: give a scenario, a map file or a mapping config\n");
      return 2;
    }
    if ((lo.array() >= hi.array()).any()) throw std::runtime_error("the bounds are empty (min >= max)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "am_map_bounds: %s\n", e.what());
    return 2;
  }
  const Eigen::Vector3d& v = which == "min" ? lo : hi;
  std::printf("[%.6g, %.6g, %.6g]\n", v.x(), v.y(), v.z());
  return 0;
}
