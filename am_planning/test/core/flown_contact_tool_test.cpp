// am_flown_contact (the soak's contact check): measured states against the scenario's boxes.
// S2-A's box 4 is the 0.6 m cube around the origin up to z = 0.6: a robot hovering level with
// its CoM at z = 0.7 right above it has its arm and end-effector inside it, one at z = 2 is
// clear of every box; the output names the goal, counts and per-goal separations, and
// malformed input is refused (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

/// Runs am_flown_contact on S2-A with `input` on stdin; returns (exit code, stdout).
std::pair<int, std::string> contact(const std::string& input) {
  char in_name[] = "/tmp/am_flown_contact_in_XXXXXX";
  const int fd = mkstemp(in_name);
  EXPECT_GE(fd, 0);
  std::FILE* f = fdopen(fd, "w");
  std::fputs(input.c_str(), f);
  std::fclose(f);
  const std::string out_name = std::string(in_name) + ".out";
  const std::string cmd = std::string(AM_FLOWN_CONTACT_EXE) + " --scenario " + AM_CONFIG_DIR +
                          "/scenarios/s2a.yaml < " + in_name + " > " + out_name + " 2>/dev/null";
  const int st = std::system(cmd.c_str());
  std::ifstream in(out_name);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(in_name);
  std::remove(out_name.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, text.str()};
}

}  // namespace

TEST(FlownContactTool, ContactAboveTheCubeAndClearHigherUp) {
  // goal t x y z qx qy qz qw theta1 theta2 (level, arm hanging forward-down as at the start)
  const auto [code, out] = contact(
      "3 10.0 0 0 0.7 0 0 0 1 1.2 0.3\n"
      "3 10.1 0 0 2.0 0 0 0 1 1.2 0.3\n"
      "4 11.0 0 0 2.0 0 0 0 2 1.2 0.3\n"  // an unnormalised quaternion is normalised
      "5 12.0 nan 0 2.0 0 0 0 1 1.2 0.3\n");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("\"samples\": 3"), std::string::npos) << out;
  EXPECT_NE(out.find("\"nonfinite\": 1"), std::string::npos) << out;
  EXPECT_NE(out.find("\"contact_samples\": 1"), std::string::npos) << out;
  EXPECT_NE(out.find("\"where\": {\"goal\": 3, \"t\": 10, \"box\": 3}"), std::string::npos) << out;
  const auto g3 = out.find("\"3\": -"), g4 = out.find("\"4\": ");
  EXPECT_NE(g3, std::string::npos) << "goal 3 penetrates: " << out;
  ASSERT_NE(g4, std::string::npos) << out;
  EXPECT_GT(std::strtod(out.c_str() + g4 + 5, nullptr), 0.5) << out;
}

TEST(FlownContactTool, MalformedInputIsRefused) {
  EXPECT_EQ(contact("1 2 3\n").first, 2);
  EXPECT_EQ(contact("x 0 0 0 1 0 0 0 1 1 0\n").first, 2);
}
