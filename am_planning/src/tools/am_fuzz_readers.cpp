// am_fuzz_readers: an in-process, seeded mutation fuzzer of the file readers (issue 10 §5):
// the scenario reader (io::loadScenario, which reads the map spec and the robot file too), the
// robot reader (io::loadRobotConfig), the map-spec reader (loadMapSpecFromScenario, then
// MapSpec::validate and, for maps of at most 10^6 voxels, OccupancyMap::fromSpec) and the .bt
// loader (OccupancyMap::loadBt). Every mutated input must either load or be refused with an
// exception whose message is not empty; a crash, a hang, or (in `make sanitize`'s build) any
// AddressSanitizer / UndefinedBehaviorSanitizer report is a finding.
//   am_fuzz_readers --config-dir DIR [--inputs N] [--seed S] [--work-dir DIR]
// Prints the counts per reader; exit 1 on a finding that did not abort the process.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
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
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeFile(const std::string& path, const std::string& data) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << data;
}

/// Tokens that break parsers in interesting ways.
const std::vector<std::string> kTokens = {
    "nan", ".nan", "-.inf", ".inf", "1e309", "-1e309", "-1", "0", "-0", "1e-300", "4294967296", "-2147483649",
    "99999999999999999999", "[", "]", "{", "}", ":", ": ", "- ", "-", "\n", "\n  ", "~", "null", "'", "\"", "&a ", "*a",
    "!!binary ", "!!int ", "#", ",", "[[[[[[[[", "]]]]", "0x7fffffff", "true", "yes", "\t", std::string(1, '\0'),
    std::string(300, '9'), "1.5", "[0, 0, 0]", "[1e9, 1e9, 1e9]", "{min: [0,0,0], max: [1,1,1]}", "octomap: x.bt"};

std::string mutateText(std::string s, std::mt19937& rng) {
  auto pos = [&](size_t n) { return n == 0 ? size_t(0) : size_t(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:  // flip a byte
        if (!s.empty()) s[pos(s.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1: {  // delete a span
        const size_t p = pos(s.size());
        s.erase(p, 1 + rng() % 40);
        break;
      }
      case 2: {  // duplicate a span
        const size_t p = pos(s.size());
        s.insert(pos(s.size()), s.substr(p, 1 + rng() % 80));
        break;
      }
      case 3:  // insert a token
        s.insert(pos(s.size() + 1), kTokens[rng() % kTokens.size()]);
        break;
      case 4: {  // replace a number by a token
        std::vector<size_t> starts;
        for (size_t i = 0; i < s.size(); ++i)
          if ((s[i] >= '0' && s[i] <= '9') && (i == 0 || !(s[i - 1] >= '0' && s[i - 1] <= '9') )) starts.push_back(i);
        if (starts.empty()) break;
        const size_t p = starts[pos(starts.size())];
        size_t q = p;
        while (q < s.size() && ((s[q] >= '0' && s[q] <= '9') || s[q] == '.' || s[q] == 'e' || s[q] == '-')) ++q;
        s.replace(p, q - p, kTokens[rng() % kTokens.size()]);
        break;
      }
      default: {  // swap two lines
        std::vector<std::string> lines;
        std::istringstream in(s);
        for (std::string l; std::getline(in, l);) lines.push_back(l);
        if (lines.size() < 2) break;
        std::swap(lines[pos(lines.size())], lines[pos(lines.size())]);
        s.clear();
        for (const auto& l : lines) s += l + "\n";
      }
    }
  }
  return s;
}

std::string mutateBinary(std::string s, std::mt19937& rng) {
  auto pos = [&](size_t n) { return n == 0 ? size_t(0) : size_t(rng() % n); };
  switch (rng() % 5) {
    case 0:  // flip bytes
      for (int k = 0, n = 1 + static_cast<int>(rng() % 8); k < n && !s.empty(); ++k)
        s[pos(s.size())] ^= static_cast<char>(1u << (rng() % 8));
      break;
    case 1:  // truncate
      s.resize(pos(s.size()));
      break;
    case 2: {  // duplicate a span
      const size_t p = pos(s.size());
      s.insert(pos(s.size()), s.substr(p, 1 + rng() % 200));
      break;
    }
    case 3: {  // edit the text header (size / res lines)
      const size_t h = std::min(s.size(), size_t(120));
      std::string head = mutateText(s.substr(0, h), rng);
      s.replace(0, h, head);
      break;
    }
    default:  // random bytes over a span
      for (size_t p = pos(s.size()), k = 0; k < 16 && p + k < s.size(); ++k) s[p + k] = static_cast<char>(rng());
  }
  return s;
}

struct Counts {
  int loaded{0}, refused{0}, findings{0};
};

/// Runs `load` and classifies the outcome; an exception without a message is a finding.
template <typename F>
void attempt(Counts* c, const char* reader, const std::string& file, F&& load) {
  try {
    load();
    ++c->loaded;
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) {
      ++c->findings;
      std::fprintf(stderr, "finding: %s refused %s with an empty message\n", reader, file.c_str());
    } else {
      ++c->refused;
    }
  } catch (...) {
    ++c->findings;
    std::fprintf(stderr, "finding: %s threw a non-std exception on %s\n", reader, file.c_str());
  }
}

struct Options {
  std::string config_dir, work_dir;
  int inputs{10000};
  uint32_t seed{1};
};

/// Fills `o` from the command line (flag-value pairs); false (usage on stderr) on bad arguments.
bool parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--config-dir") o->config_dir = argv[i + 1];
    else if (a == "--inputs") o->inputs = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--seed") o->seed = static_cast<uint32_t>(std::strtoul(argv[i + 1], nullptr, 10));
    else if (a == "--work-dir") o->work_dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: am_fuzz_readers --config-dir DIR [--inputs N] [--seed S] [--work-dir DIR]\n");
      return false;
    }
  }
  if (o->config_dir.empty() || (argc - 1) % 2 != 0) {
    std::fprintf(stderr, "usage: am_fuzz_readers --config-dir DIR [--inputs N] [--seed S] [--work-dir DIR]\n");
    return false;
  }
  return true;
}

/// The unmutated inputs: the shipped scenarios and robot file, and a small .bt.
struct Seeds {
  std::vector<std::string> yaml;
  std::string robot, bt;
};

/// Reads the seeds, and writes into the work directory the robot file the mutated scenarios
/// name and the .bt seed; false when that fails.
bool makeSeeds(const Options& o, Seeds* seeds) {
  for (const char* f : {"scenarios/s1.yaml", "scenarios/s2a.yaml", "scenarios/s2b.yaml"})
    seeds->yaml.push_back(readFile(o.config_dir + "/" + f));
  seeds->robot = readFile(o.config_dir + "/robot.yaml");
  if (seeds->robot.empty() || seeds->yaml[0].empty()) {
    std::fprintf(stderr, "am_fuzz_readers: cannot read the seed files in %s\n", o.config_dir.c_str());
    return false;
  }
  // The robot file next to the mutated scenarios (a scenario's `robot:` path is relative).
  writeFile(o.work_dir + "/robot.yaml", seeds->robot);
  writeFile(o.work_dir + "/robot.urdf", readFile(o.config_dir + "/robot.urdf"));  // robot.yaml's `urdf`
  am_mapping::MapSpec spec;
  spec.bounds_min = {-1, -1, 0};
  spec.bounds_max = {1, 1, 1};
  spec.boxes.push_back({{-0.33, -0.2, 0.0}, {0.27, 0.4, 0.71}, 0.4});
  const std::string bt = o.work_dir + "/seed.bt";
  if (!am_mapping::OccupancyMap::fromSpec(spec)->saveBt(bt)) return false;
  seeds->bt = readFile(bt);
  return true;
}

/// The outcome counts of each reader.
struct Tally {
  Counts scenario, robot, mapspec, bt;
  int findings() const { return scenario.findings + robot.findings + mapspec.findings + bt.findings; }
};

/// The files the mutated inputs are written to. Mutated scenarios live in <work>/scenarios/,
/// so that their `robot: ../robot.yaml` resolves.
struct InputFiles {
  explicit InputFiles(const std::string& work_dir)
      : scen_dir(work_dir + "/scenarios"), file(scen_dir + "/input.yaml"), robot_file(work_dir + "/input_robot.yaml"),
        bt_file(work_dir + "/input.bt") {}
  std::string scen_dir, file, robot_file, bt_file;
};

/// Input i: the readers take turns (scenario, robot, map spec, .bt).
void fuzzOne(int i, const Seeds& seeds, const InputFiles& in, std::mt19937& rng, Tally* t) {
  const std::string& file = in.file;
  switch (i % 4) {
    case 0:
      writeFile(file, mutateText(seeds.yaml[rng() % seeds.yaml.size()], rng));
      attempt(&t->scenario, "loadScenario", file, [&] {
        const auto sc = am_planning::io::loadScenario(file);
        (void)sc.planner.validate();
        (void)sc.robot.validate();
      });
      break;
    case 1:
      writeFile(in.robot_file, mutateText(seeds.robot, rng));
      attempt(&t->robot, "loadRobotConfig", in.robot_file,
              [&] { (void)am_planning::io::loadRobotConfig(in.robot_file).validate(); });
      break;
    case 2:
      writeFile(file, mutateText(seeds.yaml[rng() % seeds.yaml.size()], rng));
      attempt(&t->mapspec, "loadMapSpecFromScenario", file, [&] {
        const am_mapping::MapSpec spec = am_mapping::io::loadMapSpecFromScenario(file);
        const std::string why = spec.validate();
        if (!why.empty()) throw std::runtime_error(why);
        const Eigen::Vector3d cells = (spec.bounds_max - spec.bounds_min) / spec.resolution;
        if (cells.prod() <= 1e6) (void)am_mapping::OccupancyMap::fromSpec(spec)->numOccupied();
      });
      break;
    default:
      writeFile(in.bt_file, mutateBinary(seeds.bt, rng));
      attempt(&t->bt, "loadBt", in.bt_file, [&] { (void)am_mapping::OccupancyMap::loadBt(in.bt_file)->numOccupied(); });
  }
}

void removeWorkFiles(const std::string& work_dir, const InputFiles& in) {
  std::remove(in.file.c_str());
  std::remove(in.robot_file.c_str());
  std::remove(in.bt_file.c_str());
  std::remove((work_dir + "/robot.yaml").c_str());
  std::remove((work_dir + "/seed.bt").c_str());
  rmdir(in.scen_dir.c_str());
  rmdir(work_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseOptions(argc, argv, &o)) return 2;
  if (o.work_dir.empty()) {
    char tmpl[] = "/tmp/am_fuzz_XXXXXX";
    if (!mkdtemp(tmpl)) return 2;
    o.work_dir = tmpl;
  }
  Seeds seeds;
  if (!makeSeeds(o, &seeds)) return 2;
  std::mt19937 rng(o.seed);
  Tally t;
  const InputFiles in(o.work_dir);
  if (mkdir(in.scen_dir.c_str(), 0700) != 0) return 2;
  for (int i = 0; i < o.inputs; ++i) fuzzOne(i, seeds, in, rng, &t);
  removeWorkFiles(o.work_dir, in);
  std::printf("fuzz: %d inputs (seed %u): scenario %d loaded / %d refused, robot %d / %d, map spec %d / %d, "
              ".bt %d / %d; %d findings\n",
              o.inputs, o.seed, t.scenario.loaded, t.scenario.refused, t.robot.loaded, t.robot.refused,
              t.mapspec.loaded, t.mapspec.refused, t.bt.loaded, t.bt.refused, t.findings());
  return t.findings() == 0 ? 0 : 1;
}
