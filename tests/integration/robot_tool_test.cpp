#include <gtest/gtest.h>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::JsonParser;
using robot::test::run_args;
using robot::test::run_process;

namespace {
std::string last_line(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}
}  // namespace

TEST(RobotTool, CheckConfigJsonOnAGoodFile) {
  const auto p = run_args({ROBOT_BIN, "check-config", std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml", "--json"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto j = JsonParser::parse(last_line(p.out));
  EXPECT_TRUE(j["valid"].b);
  EXPECT_EQ(j["robot"].str, "sim-diffbot");
}

TEST(RobotTool, CheckConfigJsonOnABadFileExitsTwo) {
  const std::string path = robot::test::make_temp_dir("tool") + "/bad.yaml";
  robot::test::write_file(path, "robot:\n  name: x\n  colour: red\n");
  const auto p = run_args({ROBOT_BIN, "check-config", path, "--json"});
  EXPECT_EQ(p.exit_code, 2);
  const auto j = JsonParser::parse(last_line(p.out));
  EXPECT_FALSE(j["valid"].b);
  EXPECT_NE(j["error"].str.find("robot.colour: unknown key"), std::string::npos) << j["error"].str;
}

TEST(RobotTool, UnknownSubcommandExitsTwo) {
  EXPECT_EQ(run_args({ROBOT_BIN, "frobnicate"}).exit_code, 2);
}
