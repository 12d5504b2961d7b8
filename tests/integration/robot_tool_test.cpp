#include <gtest/gtest.h>

#include <csignal>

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

TEST(RobotTool, SimPreviewWritesAContactSheet) {
  const std::string out = robot::test::make_temp_dir("preview") + "/p.png";
  const auto p = run_args({ROBOT_BIN, "sim", "follow", "--seconds", "3", "--preview", out});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const std::string png = robot::test::read_file(out);
  ASSERT_GT(png.size(), 20000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(RobotTool, SimWithAnUnknownScenarioExitsTwo) {
  const auto p = run_args({ROBOT_BIN, "sim", "atlantis", "--preview", "/tmp/x.png"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("unknown scenario 'atlantis'"), std::string::npos) << p.err;
}

TEST(RobotTool, RecordingCutOffBySigkillStaysReadable) {
  const std::string out = robot::test::make_temp_dir("kill") + "/cut.mcap";
  robot::test::RunSpec spec;
  spec.argv = {ROBOT_BIN, "sim", "corridor", "--seconds", "300", "--out", out};
  spec.signal_after_ms = 2500;
  spec.signal = SIGKILL;
  const auto killed = run_process(spec);
  ASSERT_EQ(killed.term_signal, SIGKILL) << "the recording finished before it could be cut off";
  const auto info = run_args({ROBOT_BIN, "info", out, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = JsonParser::parse(last_line(info.out));
  EXPECT_TRUE(j["valid"].b);
  EXPECT_TRUE(j["truncated"].b);
  EXPECT_GE(j["complete_chunks"].num, 1.0);
  EXPECT_GT(j["messages"].num, 0.0);
  EXPECT_LE(j["bytes_readable"].num, j["bytes"].num);
  const auto text = run_args({ROBOT_BIN, "info", out});
  EXPECT_NE(text.out.find("TRUNCATED"), std::string::npos) << text.out;
}

TEST(RobotTool, InfoOnGarbageOrMissingFilesExitsTwo) {
  const std::string dir = robot::test::make_temp_dir("garbage");
  robot::test::write_file(dir + "/x.mcap", "this is not an mcap file at all, just text");
  const auto g = run_args({ROBOT_BIN, "info", dir + "/x.mcap"});
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("not an MCAP file"), std::string::npos) << g.err;
  EXPECT_EQ(run_args({ROBOT_BIN, "info", dir + "/missing.mcap"}).exit_code, 2);
}
