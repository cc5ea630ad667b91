// am_flown_contact: did the flown robot touch the scenario's obstacles? Reads measured states
// (odometry + joint states, e.g. recorded from the simulator) and tests the robot hull at each
// against the scenario's boxes with the exact separating-axis test of the audit
// (am_planning/safety/trajectory_audit.h: robotHullVerticesBody + hullBoxSeparation).
//   am_flown_contact --scenario FILE.yaml [--robot ROBOT.yaml] [--per-sample FILE.csv] < samples
//   am_flown_contact --boxes BOXES.txt [--robot ROBOT.yaml] [--per-sample FILE.csv] < samples
// --boxes: the obstacles as one box per line 'min_x min_y min_z max_x max_y max_z yaw' (m, rad;
// e.g. a recorded map: the scenario's boxes or the OctoMap's occupied voxels, as flight_report
// writes them), with the robot of --robot (default: the repository's config/robot.yaml);
// --robot also replaces a scenario's robot. --per-sample writes one CSV row per judged sample:
// goal,t,separation_m,box,ee_x,ee_y,ee_z (the smallest hull separation over the boxes, which box,
// and the end-effector by the forward kinematics; separation empty with no boxes).
// One sample per input line, whitespace separated:
//   goal t x y z qx qy qz qw theta1 theta2
// (goal: any integer label, e.g. the goal index; t: s; position m; orientation R_W_B as a
// quaternion, normalised here; joints rad). Prints one JSON object: samples, nonfinite (lines
// with a non-finite or zero-quaternion sample, not judged), contact_samples (separation <= 0),
// min_separation_m and where (goal, t, box index), and per_goal {label: min separation}.
// Exit 0 when it ran (whatever it found), 2 on bad input.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "am_planning/io/robot_config_yaml.h"
#include "am_planning/io/scenario_yaml.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/safety/trajectory_audit.h"
#include "tool_json.h"
#include "tool_paths.h"

using namespace am_planning;
using am_planning::tools::jnum;

namespace {

struct Options {
  std::string scenario, boxes, robot, per_sample;
};

const char* kUsage =
    "usage: am_flown_contact (--scenario FILE.yaml | --boxes BOXES.txt) [--robot ROBOT.yaml] "
    "[--per-sample FILE.csv] < samples\n";

/// Parses the options; false (said on stderr) on bad arguments.
bool parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string* target = a == "--scenario" ? &o->scenario
                          : a == "--boxes"  ? &o->boxes
                          : a == "--robot"  ? &o->robot
                          : a == "--per-sample" ? &o->per_sample
                                                : nullptr;
    if (!target || i + 1 >= argc) {
      std::cerr << "am_flown_contact: unknown or incomplete argument '" << a << "'\n" << kUsage;
      return false;
    }
    *target = argv[++i];
  }
  if (o->scenario.empty() == o->boxes.empty()) {
    std::cerr << "am_flown_contact: exactly one of --scenario and --boxes is required\n" << kUsage;
    return false;
  }
  return true;
}

/// The boxes of a --boxes file ('min_x min_y min_z max_x max_y max_z yaw' per line; '#' comments).
std::vector<am_mapping::BoxObstacle> readBoxes(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::vector<am_mapping::BoxObstacle> boxes;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::istringstream fields(line);
    am_mapping::BoxObstacle b;
    fields >> b.min.x() >> b.min.y() >> b.min.z() >> b.max.x() >> b.max.y() >> b.max.z() >> b.yaw;
    const std::string why = fields ? b.validate() : "expected 'min_x min_y min_z max_x max_y max_z yaw'";
    if (!why.empty()) throw std::runtime_error(file + ":" + std::to_string(n) + ": " + why);
    boxes.push_back(b);
  }
  return boxes;
}

/// The scenario (or the boxes with the robot) the samples are judged against.
io::Scenario loadWorld(const Options& o) {
  io::Scenario sc;
  if (!o.scenario.empty()) {
    sc = io::loadScenario(o.scenario);
  } else {
    sc.name = o.boxes;
    sc.map.boxes = readBoxes(o.boxes);
    sc.robot = io::loadRobotConfig(tools::defaultRepoDir() + "/config/robot.yaml");
  }
  if (!o.robot.empty()) sc.robot = io::loadRobotConfig(o.robot);
  return sc;
}

/// One input line: the goal label and t x y z qx qy qz qw theta1 theta2.
struct Sample {
  long goal{0};
  double v[10]{};
};

/// Reads `line` into `s`; false when it is not 'goal t x y z qx qy qz qw theta1 theta2'.
bool parseSample(const std::string& line, Sample* s) {
  // strtod, not operator>>: "nan" and "inf" are samples (counted as non-finite), not errors.
  std::istringstream in(line);
  std::string tok[11];
  for (std::string& t : tok) in >> t;
  bool ok = static_cast<bool>(in);
  char* end = nullptr;
  if (ok) {
    s->goal = std::strtol(tok[0].c_str(), &end, 10);
    ok = *end == '\0';
  }
  for (int k = 0; ok && k < 10; ++k) {
    s->v[k] = std::strtod(tok[k + 1].c_str(), &end);
    ok = *end == '\0';
  }
  return ok;
}

/// What the samples show: counts, the smallest separation and where, per goal the smallest.
struct Contact {
  long samples = 0, nonfinite = 0, contacts = 0;
  double min_sep = std::numeric_limits<double>::infinity(), worst_t = 0.0;
  long worst_goal = -1;
  int worst_box = -1;
  std::map<long, double> per_goal;

  std::ofstream* rows = nullptr;  ///< --per-sample, when given

  /// Judges the hull at one sample against every box.
  void add(const io::Scenario& sc, const Sample& smp) {
    const double* v = smp.v;
    const Eigen::Vector3d p(v[1], v[2], v[3]);
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const Eigen::Vector2d theta(v[8], v[9]);
    if (!p.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-9 || !theta.allFinite()) {
      ++nonfinite;
      return;
    }
    q.normalize();
    const Eigen::Matrix3d R = q.toRotationMatrix();
    std::vector<Eigen::Vector3d> hull;
    for (const auto& b : robotHullVerticesBody(sc.robot, theta)) hull.push_back(p + R * b);
    ++samples;
    double sep = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (std::size_t i = 0; i < sc.map.boxes.size(); ++i) {
      const double s = hullBoxSeparation(hull, sc.map.boxes[i]);
      if (s < sep) {
        sep = s;
        nearest = static_cast<int>(i);
      }
      if (s < min_sep) {
        min_sep = s;
        worst_goal = smp.goal;
        worst_t = v[0];
        worst_box = static_cast<int>(i);
      }
    }
    if (sep <= 0.0) ++contacts;
    if (rows) {
      const Eigen::Vector3d ee = p + R * armForwardKinematics(sc.robot, theta).endEffector();
      *rows << smp.goal << "," << jnum(v[0]) << "," << (std::isfinite(sep) ? jnum(sep) : "") << "," << nearest << ","
            << jnum(ee.x()) << "," << jnum(ee.y()) << "," << jnum(ee.z()) << "\n";
    }
    auto it = per_goal.find(smp.goal);
    if (it == per_goal.end() || sep < it->second) per_goal[smp.goal] = sep;
  }

  void print(const io::Scenario& sc) const {
    std::cout << "{\"scenario\": \"" << sc.name << "\", \"boxes\": " << sc.map.boxes.size() << ", \"samples\": " << samples
              << ", \"nonfinite\": " << nonfinite << ", \"contact_samples\": " << contacts
              << ", \"min_separation_m\": " << (std::isfinite(min_sep) ? jnum(min_sep) : "null")
              << ", \"where\": {\"goal\": " << worst_goal << ", \"t\": " << jnum(worst_t) << ", \"box\": " << worst_box
              << "}, \"per_goal\": {";
    bool first = true;
    for (const auto& [g, s] : per_goal) {
      std::cout << (first ? "" : ", ") << "\"" << g << "\": " << (std::isfinite(s) ? jnum(s) : "null");
      first = false;
    }
    std::cout << "}}\n";
  }
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseOptions(argc, argv, &o)) return 2;
  io::Scenario sc;
  try {
    sc = loadWorld(o);
  } catch (const std::exception& e) {
    std::cerr << "am_flown_contact: " << e.what() << "\n";
    return 2;
  }
  Contact contact;
  std::ofstream rows;
  if (!o.per_sample.empty()) {
    rows.open(o.per_sample);
    if (!rows) {
      std::cerr << "am_flown_contact: cannot write " << o.per_sample << "\n";
      return 2;
    }
    rows << "goal,t,separation_m,box,ee_x,ee_y,ee_z\n";
    contact.rows = &rows;
  }
  long line_no = 0;
  std::string line;
  while (std::getline(std::cin, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Sample smp;
    if (!parseSample(line, &smp)) {
      std::cerr << "am_flown_contact: line " << line_no << ": expected 'goal t x y z qx qy qz qw theta1 theta2'\n";
      return 2;
    }
    contact.add(sc, smp);
  }
  contact.print(sc);
  return 0;
}
