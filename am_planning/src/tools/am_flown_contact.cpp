// am_flown_contact: did the flown robot touch the scenario's obstacles? Reads measured states
// (odometry + joint states, e.g. recorded from the simulator) and tests the robot hull at each
// against the scenario's boxes with the exact separating-axis test of the audit
// (am_planning/safety/trajectory_audit.h: robotHullVerticesBody + hullBoxSeparation).
//   am_flown_contact --scenario FILE.yaml < samples
// One sample per input line, whitespace separated:
//   goal t x y z qx qy qz qw theta1 theta2
// (goal: any integer label, e.g. the goal index; t: s; position m; orientation R_W_B as a
// quaternion, normalised here; joints rad). Prints one JSON object: samples, nonfinite (lines
// with a non-finite or zero-quaternion sample, not judged), contact_samples (separation <= 0),
// min_separation_m and where (goal, t, box index), and per_goal {label: min separation}.
// Exit 0 when it ran (whatever it found), 2 on bad input.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "am_planning/io/scenario_yaml.h"
#include "am_planning/model/robot_model.h"
#include "am_planning/safety/trajectory_audit.h"
#include "tool_json.h"

using namespace am_planning;
using am_planning::tools::jnum;

namespace {

struct Options {
  std::string scenario;
};

/// Parses --scenario FILE.yaml; false (said on stderr) on bad arguments.
bool parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenario" && i + 1 < argc) {
      o->scenario = argv[++i];
    } else {
      std::cerr << "am_flown_contact: unknown argument '" << a << "'\nusage: am_flown_contact --scenario FILE.yaml < samples\n";
      return false;
    }
  }
  if (o->scenario.empty()) {
    std::cerr << "am_flown_contact: --scenario is required\n";
    return false;
  }
  return true;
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
    for (std::size_t i = 0; i < sc.map.boxes.size(); ++i) {
      const double s = hullBoxSeparation(hull, sc.map.boxes[i]);
      if (s < sep) sep = s;
      if (s < min_sep) {
        min_sep = s;
        worst_goal = smp.goal;
        worst_t = v[0];
        worst_box = static_cast<int>(i);
      }
    }
    if (sep <= 0.0) ++contacts;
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
    sc = io::loadScenario(o.scenario);
  } catch (const std::exception& e) {
    std::cerr << "am_flown_contact: " << e.what() << "\n";
    return 2;
  }
  Contact contact;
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
