// am_bench_online (issue 18 §7) on two small worlds with both sensors: it runs, and its JSON
// has the keys the bench stage `online` and the renderer read. No timing assertions.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(BenchOnlineTool, TwoWorldsBothSensorsWriteTheStageKeys) {
  const std::string base = "/tmp/am_bench_online_test_" + std::to_string(getpid());
  const std::string cmd = std::string(AM_BENCH_ONLINE_EXE) + " --config-dir " + AM_CONFIG_DIR +
                          " --worlds 2 --families 0 --sensor both --max-sim 6 --threads 2 --json " + base +
                          ".json --flights-json " + base + ".flights.json --snapshot random_1 --snapshot-json " + base +
                          ".snap.json > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  const std::string js = slurp(base + ".json");
  for (const char* sensor : {"\"camera\": {", "\"lidar\": {"}) {
    const size_t at = js.find(sensor);
    ASSERT_NE(at, std::string::npos) << sensor << " in " << js;
    const std::string part = js.substr(at, js.find("\"by_family\"", at) - at);
    for (const char* key : {"\"worlds\": 2", "\"success_rate\": ", "\"contacts\": ", "\"committed_into_unknown\": ",
                            "\"t_ratio_median\": ", "\"replans_per_flight\": ", "\"replan_ms_p50\": ",
                            "\"replan_ms_p95\": ", "\"insert_ms_p95\": ", "\"sensor_ms_p95\": ", "\"by_heading\": {"})
      EXPECT_NE(part.find(key), std::string::npos) << key << " missing for " << sensor << " in " << js;
  }
  EXPECT_NE(js.find("\"targets\": {"), std::string::npos) << js;
  EXPECT_NE(js.find("\"known_map\": {\"worlds\": 2"), std::string::npos) << js;
  const std::string flights = slurp(base + ".flights.json");
  EXPECT_NE(flights.find("\"world\": \"random_1\""), std::string::npos) << flights.substr(0, 400);
  EXPECT_NE(flights.find("\"sensor\": \"lidar\""), std::string::npos) << flights.substr(0, 400);
  EXPECT_NE(slurp(base + ".snap.json").find("\"snapshots\": ["), std::string::npos);
  for (const char* ext : {".json", ".flights.json", ".snap.json"}) std::remove((base + ext).c_str());
}

TEST(BenchOnlineTool, AScenarioFileIsFlownAsAWorldOfItsOwnFamily) {
  const std::string base = "/tmp/am_bench_online_scenario_" + std::to_string(getpid());
  const std::string cmd = std::string(AM_BENCH_ONLINE_EXE) + " --config-dir " + AM_CONFIG_DIR +
                          " --worlds 0 --families 0 --scenario " + AM_CONFIG_DIR + "/scenarios/s2a.yaml" +
                          " --sensor lidar --max-sim 3 --threads 1 --flights-json " + base + ".flights.json > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  const std::string flights = slurp(base + ".flights.json");
  EXPECT_NE(flights.find("\"world\": \"s2a\", \"family\": \"scenario\""), std::string::npos) << flights.substr(0, 400);
  std::remove((base + ".flights.json").c_str());
}

TEST(BenchOnlineTool, BadArgumentsAreRefused) {
  const std::string exe = AM_BENCH_ONLINE_EXE;
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " --worlds 0 --scenario /nonexistent.yaml > /dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " --sensor sonar > /dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " --worlds > /dev/null 2>&1").c_str())), 2);
}
