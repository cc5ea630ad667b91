// Runs the am_plan executable on the shipped scenarios and checks issue 3's targets (all but
// timing): success, S1 arrival/path, polyhedron sooner than sphere, S2-A goal pose accuracy
// and arrival, S2-B direction range, and every success re-checked here from its 1 ms CSV:
// limits within 1 %, exact start state, zero end rates, hull never intersecting a box.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "am_planning/io/scenario_yaml.h"
#include "am_planning/safety/trajectory_audit.h"

using namespace am_planning;

namespace {

struct PlanRun {
  int exit_code{-1};
  std::string out;
};

/// Runs am_plan with `args`, its stderr to `stderr_file`; planning runs get a generous
/// wall-clock cap (--max-time 60) so the outcome never depends on the machine's load.
PlanRun runPlan(const std::string& args, bool generous_cap = true, const std::string& stderr_file = "/dev/null") {
  PlanRun r;
  const std::string cmd =
      std::string(AM_PLAN_EXE) + " " + args + (generous_cap ? " --max-time 60" : "") + " 2>" + stderr_file;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// Number after "key": in a flat JSON text (keys used here are unique in am_plan's output).
double jsonNumber(const std::string& js, const std::string& key) {
  const auto k = js.find("\"" + key + "\": ");
  if (k == std::string::npos) return NAN;
  return std::strtod(js.c_str() + k + key.size() + 4, nullptr);
}
std::string jsonString(const std::string& js, const std::string& key) {
  const auto k = js.find("\"" + key + "\": \"");
  if (k == std::string::npos) return "";
  const auto b = k + key.size() + 5;
  return js.substr(b, js.find('"', b) - b);
}
Eigen::Vector3d jsonVec(const std::string& js, const std::string& key) {
  const auto k = js.find("\"" + key + "\": [");
  Eigen::Vector3d v(NAN, NAN, NAN);
  if (k == std::string::npos) return v;
  std::sscanf(js.c_str() + k + key.size() + 4, "[%lf, %lf, %lf]", &v.x(), &v.y(), &v.z());
  return v;
}

const std::string kHeader =
    "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate,theta1,theta2,theta1_rate,theta2_rate,ee_x,ee_y,ee_z,ee_dx,ee_dy,ee_dz";

std::string scenarioPath(const std::string& name) { return std::string(AM_CONFIG_DIR) + "/scenarios/" + name + ".yaml"; }

struct Outcome {
  std::string json;
  double T{NAN}, path{NAN};
};

/// The output is one JSON line holding every key the tests read.
void expectJsonLine(const std::string& out) {
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one JSON object on one line";
  for (const char* key : {"status", "reason", "arrival_time_s", "path_length_m", "time_ms", "corridor", "nlp", "total",
                          "iterations", "segments", "cost", "x", "psi", "theta", "min_clearance_m", "ee_final"})
    EXPECT_NE(out.find("\"" + std::string(key) + "\":"), std::string::npos) << key;
}

/// The rows of the CSV written by --csv, after checking its header.
std::vector<std::vector<double>> readCsv(const std::string& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, kHeader);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 22u);
    rows.push_back(v);
  }
  return rows;
}

/// The samples run from 0 to T, start at the requested state and end at rest.
void expectStartAndEnd(const std::vector<std::vector<double>>& rows, const io::Scenario& sc, double T) {
  EXPECT_NEAR(rows.front()[0], 0.0, 1e-12);
  EXPECT_NEAR(rows.back()[0], T, 1e-5);  // 0 to T inclusive
  const StartState& st = sc.request.start;
  const auto& r0 = rows.front();
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(r0[1 + d], st.position(d), 1e-8);
    EXPECT_NEAR(r0[4 + d], st.velocity(d), 1e-8);
    EXPECT_NEAR(r0[7 + d], st.acceleration(d), 1e-8);
  }
  EXPECT_NEAR(r0[10], st.yaw, 1e-8);
  EXPECT_NEAR(r0[11], st.yaw_rate, 1e-8);
  EXPECT_NEAR(r0[12], st.joints(0), 1e-8);
  EXPECT_NEAR(r0[13], st.joints(1), 1e-8);
  const auto& rT = rows.back();
  for (int c : {4, 5, 6, 7, 8, 9, 11, 14, 15}) EXPECT_NEAR(rT[c], 0.0, 1e-6) << "end rate column " << c;
}

/// Every sample within the limits (1 %) and the joint range, its hull clear of every box.
void expectLimitsAndNoCollision(const std::vector<std::vector<double>>& rows, const io::Scenario& sc) {
  const DynamicLimits& L = sc.planner.limits;
  int collisions = 0;
  double worst = 0.0;
  for (const auto& v : rows) {
    for (int d = 0; d < 3; ++d) {
      worst = std::max(worst, std::abs(v[4 + d]) / L.v_max(d));
      worst = std::max(worst, std::abs(v[7 + d]) / L.a_max(d));
    }
    worst = std::max(worst, std::abs(v[11]) / L.yaw_rate_max);
    worst = std::max(worst, std::abs(v[14]) / L.joint_rate_max(0));
    worst = std::max(worst, std::abs(v[15]) / L.joint_rate_max(1));
    for (int j = 0; j < 2; ++j) {
      EXPECT_GE(v[12 + j], sc.robot.jointMin()(j) - 1e-6);
      EXPECT_LE(v[12 + j], sc.robot.jointMax()(j) + 1e-6);
    }
    // The hull at this instant, with the full attitude from (acceleration, yaw).
    CoupledState s;
    s.position = {v[1], v[2], v[3]};
    s.R_W_B = attitudeFromFlatOutputs(Eigen::Vector3d(v[7], v[8], v[9]), v[10]);
    s.joints = jointVector({v[12], v[13]});
    const auto hull = robotHullWorld(sc.robot, s);
    for (const auto& b : sc.map.boxes)
      if (hullIntersectsBox(hull, b)) {
        ++collisions;
        break;
      }
  }
  EXPECT_LE(worst, 1.01) << "a limit is exceeded by more than 1 %";
  EXPECT_EQ(collisions, 0);
}

/// Plans, then re-checks the 1 ms CSV independently of the planner's own checks.
Outcome planAndAudit(const std::string& scenario, const std::string& envelope, bool expect_success) {
  Outcome o;
  const std::string csv = ::testing::TempDir() + "/am_plan_" + scenario + "_" + envelope + ".csv";
  std::remove(csv.c_str());
  const PlanRun r = runPlan("--scenario " + scenarioPath(scenario) + " --envelope " + envelope + " --dt 0.001 --csv " + csv);
  o.json = r.out;
  expectJsonLine(r.out);
  const std::string status = jsonString(r.out, "status");
  if (!expect_success && status != "success") {
    // The sphere may be infeasible, but then explicitly so.
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_FALSE(jsonString(r.out, "reason").empty());
    return o;
  }
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(status, "success") << r.out;
  o.T = jsonNumber(r.out, "arrival_time_s");
  o.path = jsonNumber(r.out, "path_length_m");

  const io::Scenario sc = io::loadScenario(scenarioPath(scenario));
  const std::vector<std::vector<double>> rows = readCsv(csv);
  EXPECT_GT(rows.size(), 100u);
  if (rows.empty()) return o;
  expectStartAndEnd(rows, sc, o.T);
  expectLimitsAndNoCollision(rows, sc);
  return o;
}

/// The JSON without its wall-clock timings ("time_ms": {...}).
std::string withoutTimings(std::string js) {
  const auto k = js.find("\"time_ms\": {");
  if (k != std::string::npos) js.erase(k, js.find('}', k) + 1 - k);
  return js;
}

/// Lines of `text` that start with "[planner] ".
int plannerLines(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind("[planner] ", 0) == 0 ? 1 : 0;
  return n;
}

std::string readText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(AmPlan, Scenario1PolyhedronMeetsTableIAndBeatsTheSphere) {
  const Outcome poly = planAndAudit("s1", "polyhedron", true);
  EXPECT_LE(poly.T, 14.67);
  EXPECT_LE(poly.path, 3.60);
  const Outcome sphere = planAndAudit("s1", "sphere", false);
  if (std::isfinite(sphere.T)) {
    EXPECT_LT(poly.T, sphere.T);
  }
  const Eigen::Vector3d ee = jsonVec(poly.json, "position");
  EXPECT_LT((ee - Eigen::Vector3d(1.6, 0.0, 1.2)).norm(), 1e-3);
}

TEST(AmPlan, Scenario2AReachesTheFixedPose) {
  const Outcome o = planAndAudit("s2a", "polyhedron", true);
  EXPECT_LE(o.T, 18.55);
  const Eigen::Vector3d ee = jsonVec(o.json, "position");
  const Eigen::Vector3d dir = jsonVec(o.json, "direction");
  EXPECT_LE((ee - Eigen::Vector3d(-1.6, -2.0, 1.1)).norm(), 1e-3);
  EXPECT_LE(std::acos(std::clamp(dir.normalized().dot(Eigen::Vector3d(0, -1, 0)), -1.0, 1.0)) * 180.0 / M_PI, 0.1);
  planAndAudit("s2a", "sphere", false);
}

TEST(AmPlan, Scenario2BEndsInsideTheDirectionRange) {
  const Outcome o = planAndAudit("s2b", "polyhedron", true);
  const Eigen::Vector3d dir = jsonVec(o.json, "direction");
  const Eigen::Vector3d lo(-0.6, -0.9, 0.0), hi(-0.4, -0.8, 0.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(dir(c), lo(c) - 1e-6) << c;
    EXPECT_LE(dir(c), hi(c) + 1e-6) << c;
  }
  planAndAudit("s2b", "sphere", false);
}

// The constrained scenes (issue 12, generated by am_bench_families): a 0.93 x 0.65 m window,
// an EE goal 0.15 m inside a shelf bay, a three-wall slalom. The polyhedron plans them, the
// sphere (which cannot fit) fails explicitly.
TEST(AmPlan, ConstrainedScenesWindowRecessSlalom) {
  for (const char* name : {"window", "recess", "slalom"}) {
    SCOPED_TRACE(name);
    const Outcome poly = planAndAudit(name, "polyhedron", true);
    EXPECT_NE(poly.json.find("\"search_clearance_m\":"), std::string::npos);
    const double clearance = jsonNumber(poly.json, "search_clearance_m");
    EXPECT_GT(clearance, 0.0);
    EXPECT_LE(clearance, 0.4 + 1e-9);
    // The window is narrower than twice the configured inflation radius (0.40 m): only a
    // tighter search clearance finds its path.
    if (std::string(name) == "window") {
      EXPECT_LT(clearance, 0.4);
    }
    const Outcome sphere = planAndAudit(name, "sphere", false);
    EXPECT_FALSE(std::isfinite(sphere.T)) << "the 0.6 m sphere cannot fit " << name;
  }
}

TEST(AmPlan, BadInputExitsTwoNamingFileKeyAndValue) {
  const std::string bad = ::testing::TempDir() + "/am_plan_bad.yaml";
  {
    std::ifstream in(scenarioPath("s1"));
    std::ofstream out(bad);
    out << in.rdbuf() << "\nspeed_bonus: 3\n";
  }
  PlanRun r = runPlan("--scenario " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("speed_bonus"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
  r = runPlan("--scenario " + scenarioPath("s1") + " --envelope cube");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("cube"), std::string::npos);
  r = runPlan("--scenario /nonexistent/x.yaml");
  EXPECT_EQ(r.exit_code, 2);
  r = runPlan("", false);
  EXPECT_EQ(r.exit_code, 2);
  r = runPlan("--scenario " + scenarioPath("s1") + " --max-time 0", false);
  EXPECT_EQ(r.exit_code, 2);
}

// --diagnostics: the planner's diagnostic lines on stderr, prefixed "[planner] " (none
// without it), and the same JSON on stdout.
TEST(AmPlan, DiagnosticsGoToStderrAndLeaveTheJson) {
  const std::string plain_err = ::testing::TempDir() + "/am_plan_plain.err";
  const std::string diag_err = ::testing::TempDir() + "/am_plan_diagnostics.err";
  const PlanRun plain = runPlan("--scenario " + scenarioPath("s1"), true, plain_err);
  const PlanRun diag = runPlan("--scenario " + scenarioPath("s1") + " --diagnostics", true, diag_err);
  EXPECT_EQ(plain.exit_code, 0) << plain.out;
  EXPECT_EQ(diag.exit_code, plain.exit_code) << diag.out;
  EXPECT_EQ(withoutTimings(diag.out), withoutTimings(plain.out));
  EXPECT_NE(withoutTimings(diag.out).find("\"status\": \"success\""), std::string::npos) << diag.out;
  EXPECT_GE(plannerLines(readText(diag_err)), 1) << readText(diag_err);
  EXPECT_EQ(plannerLines(readText(plain_err)), 0) << readText(plain_err);
}

TEST(AmPlan, TinyTimeCapExitsOneWithTimeLimit) {
  // Deterministic: 1 ns is over before the first check.
  const PlanRun r = runPlan("--scenario " + scenarioPath("s1") + " --max-time 1e-9", false);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(jsonString(r.out, "status"), "time_limit") << r.out;
  EXPECT_FALSE(jsonString(r.out, "reason").empty());
}

TEST(AmPlan, InfeasibleGoalExitsOne) {
  const std::string f = ::testing::TempDir() + "/am_plan_infeasible.yaml";
  {
    std::ifstream in(scenarioPath("s1"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const std::string from = "ee_position: [1.6, 0.0, 1.2]";
    text.replace(text.find(from), from.size(), "ee_position: [0.3, 0.0, 0.6]");  // inside the wall
    const std::string rob = "robot: ../robot.yaml";
    text.replace(text.find(rob), rob.size(), "robot: " + std::string(AM_CONFIG_DIR) + "/robot.yaml");
    std::ofstream(f) << text;
  }
  const PlanRun r = runPlan("--scenario " + f);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(jsonString(r.out, "status"), "goal_in_collision");
}

// The arm from the shipped robot's URDF (issue 22): config/robot.urdf, through robot.yaml's
// `urdf` or --urdf, gives the plans of the closed-form pitch-pitch description to the last
// printed digit.
TEST(AmPlan, TheShippedUrdfGivesTheRobotYamlPlans) {
  // robot.yaml takes its arm from config/robot.urdf; the same arm described by the pitch-pitch
  // keys of the paper's closed form (an older robot file) must give the same plans.
  const std::string config = AM_CONFIG_DIR, urdf = config + "/robot.urdf";
  const std::string legacy = ::testing::TempDir() + "/am_plan_pitch_pitch_robot.yaml";
  {
    std::ofstream out(legacy);
    out << "shoulder_offset: 0.09\nlink1_length: 0.23\nlink2_length: 0.27\njoint_min: [0.40, -1.0]\n"
           "joint_max: [3.14, 1.57]\nbody_vertices: [[0.345, 0, 0], [-0.345, 0, 0], [0, 0.345, 0], [0, -0.345, 0]]\n"
           "multirotor_mass: 2.58\narm_mass: 0.35\n";
  }
  for (const std::string s : {"s1", "s2a", "s2b"}) {
    SCOPED_TRACE(s);
    std::ifstream in(scenarioPath(s));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "robot: ../robot.yaml";
    ASSERT_NE(text.find(key), std::string::npos);
    text.replace(text.find(key), key.size(), "robot: " + legacy);
    const std::string closed_form = ::testing::TempDir() + "/am_plan_pitch_pitch_" + s + ".yaml";
    std::ofstream(closed_form) << text;
    const PlanRun yaml = runPlan("--scenario " + scenarioPath(s));
    const PlanRun from_urdf = runPlan("--scenario " + scenarioPath(s) + " --urdf " + urdf);
    const PlanRun from_keys = runPlan("--scenario " + closed_form);
    EXPECT_EQ(yaml.exit_code, 0) << yaml.out;
    EXPECT_EQ(from_urdf.exit_code, 0) << from_urdf.out;
    EXPECT_EQ(withoutTimings(from_urdf.out), withoutTimings(yaml.out));
    EXPECT_EQ(withoutTimings(from_keys.out), withoutTimings(yaml.out));
  }
  // A chain of another length than the scenario's start joints is refused, naming the key: the
  // chain to shoulder_link has joint1 only.
  const PlanRun one = runPlan("--scenario " + scenarioPath("s1") + " --urdf " + urdf + " --tip-link shoulder_link");
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.out.find("start.joints"), std::string::npos) << one.out;
  const PlanRun missing = runPlan("--scenario " + scenarioPath("s1") + " --urdf " + urdf + " --tip-link gripper");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("no link 'gripper'"), std::string::npos) << missing.out;
}
