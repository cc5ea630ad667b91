// Seeded mutation fuzzing of the file readers, in process (run by `make sanitize` under
// AddressSanitizer + UndefinedBehaviorSanitizer, which turn a memory error or UB into a crash):
//   am_fuzz_readers [--inputs N] [--seed S] [--config-dir DIR] [--work-dir DIR]
// For each reader (scenario, robot, map spec, .bt) N inputs are made from the shipped files
// (config/scenarios/*.yaml, config/robot.yaml; a .bt written by OccupancyMap::saveBt) by 1-4
// random mutations each (byte flips, span deletions and duplications, insertions of YAML
// tokens and extreme numbers, truncation), written to a file and read. A reader must either
// return or throw a std::exception naming the problem; anything else is a finding. Prints one
// JSON object with the counts; exit 1 on findings.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "am_mapping/io/map_spec_yaml.h"
#include "am_mapping/occupancy_map.h"
#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeFile(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << data;
}

const std::vector<std::string> kTokens = {
    ": ",  "\n", "- ", "[", "]", "{", "}", ",", "nan", ".inf", "-.inf", "1e308", "-1e308", "1e-320", "0",
    "-1",  "2147483648", "99999999999999999999", "~", "null", "''", "\"", "&a", "*a", "!!binary", "<<: *a",
    "\t",  "#", "yes", "[[[[[[[[", "]]]]", "map:", "robot: ../robot.yaml", "octomap: /nonexistent.bt",
    "size 999999999\n", "res -1\n", "res 0\n", "id OcTree\n", "data\n"};

std::string mutate(std::string s, std::mt19937& rng) {
  std::uniform_int_distribution<int> ops(1, 4);
  const int n = ops(rng);
  for (int k = 0; k < n; ++k) {
    const std::size_t len = s.size();
    std::uniform_int_distribution<std::size_t> pos(0, len == 0 ? 0 : len - 1);
    std::uniform_int_distribution<std::size_t> span(1, std::max<std::size_t>(1, std::min<std::size_t>(len, 64)));
    switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
      case 0:  // flip bits of one byte
        if (len) s[pos(rng)] ^= static_cast<char>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
        break;
      case 1:  // delete a span
        if (len) s.erase(pos(rng), span(rng));
        break;
      case 2: {  // duplicate a span
        if (!len) break;
        const std::size_t p = pos(rng);
        s.insert(pos(rng), s.substr(p, span(rng)));
        break;
      }
      case 3:  // insert a token
        s.insert(len ? pos(rng) : 0, kTokens[std::uniform_int_distribution<std::size_t>(0, kTokens.size() - 1)(rng)]);
        break;
      case 4:  // replace a number-like character by a token
        if (len) {
          const std::size_t p = pos(rng);
          s.replace(p, 1, kTokens[std::uniform_int_distribution<std::size_t>(0, kTokens.size() - 1)(rng)]);
        }
        break;
      default:  // truncate
        if (len) s.resize(pos(rng));
        break;
    }
  }
  return s;
}

struct Counts {
  long inputs{0}, accepted{0}, rejected{0}, findings{0};
};

/// Feeds `inputs` mutations of the seeds to `read` (which reads the file at path).
Counts fuzz(const std::string& name, const std::vector<std::string>& seeds, const std::string& path, long inputs,
            std::mt19937& rng, const std::function<void(const std::string&)>& read) {
  Counts c;
  for (long i = 0; i < inputs; ++i) {
    writeFile(path, mutate(seeds[static_cast<std::size_t>(i) % seeds.size()], rng));
    ++c.inputs;
    try {
      read(path);
      ++c.accepted;
    } catch (const std::exception&) {
      ++c.rejected;  // bad input reported with a reason: the expected outcome
    } catch (...) {
      ++c.findings;
      std::fprintf(stderr, "%s: input %ld threw a non-std exception (kept as %s.finding)\n", name.c_str(), i,
                   path.c_str());
      writeFile(path + ".finding", readFile(path));
    }
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  long inputs = 10000;
  unsigned seed = 1;
  std::string config_dir = AM_FUZZ_CONFIG_DIR, work_dir = "/tmp";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--inputs") inputs = std::atol(argv[i + 1]);
    else if (a == "--seed") seed = static_cast<unsigned>(std::atol(argv[i + 1]));
    else if (a == "--config-dir") config_dir = argv[i + 1];
    else if (a == "--work-dir") work_dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: am_fuzz_readers [--inputs N] [--seed S] [--config-dir DIR] [--work-dir DIR]\n");
      return 2;
    }
  }
  std::mt19937 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  // Scenario files reference ../robot.yaml: fuzzed copies live in work_dir/scenarios/.
  const std::string scen_dir = work_dir + "/scenarios";
  std::system(("mkdir -p '" + scen_dir + "'").c_str());
  writeFile(work_dir + "/robot.yaml", readFile(config_dir + "/robot.yaml"));
  std::vector<std::string> scenarios;
  for (const char* s : {"s1", "s2a", "s2b"}) scenarios.push_back(readFile(config_dir + "/scenarios/" + s + ".yaml"));
  const std::vector<std::string> robots = {readFile(config_dir + "/robot.yaml")};
  // A .bt seed: the S2-A boxes rasterised and saved.
  const std::string bt_seed_path = work_dir + "/seed.bt";
  am_mapping::OccupancyMap::fromSpec(am_mapping::io::loadMapSpecFromScenario(config_dir + "/scenarios/s2a.yaml"))
      ->saveBt(bt_seed_path);
  const std::vector<std::string> bts = {readFile(bt_seed_path)};

  const Counts sc = fuzz("scenario", scenarios, scen_dir + "/fuzz.yaml", inputs, rng,
                         [](const std::string& p) { am_planning::io::loadScenario(p); });
  const Counts ro = fuzz("robot", robots, work_dir + "/fuzz_robot.yaml", inputs, rng,
                         [](const std::string& p) { am_planning::io::loadRobotConfig(p); });
  const Counts ms = fuzz("map_spec", scenarios, scen_dir + "/fuzz_map.yaml", inputs, rng,
                         [](const std::string& p) { am_mapping::io::loadMapSpecFromScenario(p); });
  const Counts bt = fuzz("bt", bts, work_dir + "/fuzz.bt", inputs, rng,
                         [](const std::string& p) { am_mapping::OccupancyMap::loadBt(p); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long findings = sc.findings + ro.findings + ms.findings + bt.findings;
  auto obj = [](const Counts& c) {
    std::ostringstream o;
    o << "{\"inputs\": " << c.inputs << ", \"accepted\": " << c.accepted << ", \"rejected\": " << c.rejected
      << ", \"findings\": " << c.findings << "}";
    return o.str();
  };
  std::printf("{\"seed\": %u, \"seconds\": %.1f, \"scenario\": %s, \"robot\": %s, \"map_spec\": %s, \"bt\": %s, "
              "\"findings\": %ld}\n",
              seed, s, obj(sc).c_str(), obj(ro).c_str(), obj(ms).c_str(), obj(bt).c_str(), findings);
  return findings == 0 ? 0 : 1;
}
