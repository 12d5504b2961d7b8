// robotd --config refuses bad files with a message naming file, line and key, and exit code 2.
#include <gtest/gtest.h>

#include "tests/support/run_process.hpp"

using robot::test::run_args;
using robot::test::run_process;

namespace {
std::string shipped_sim_config() { return robot::test::read_file(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml"); }

robot::test::ProcessResult run_config(const std::string& text) {
  const std::string path = robot::test::make_temp_dir("cfgerr") + "/robot.yaml";
  robot::test::write_file(path, text);
  return run_args({ROBOTD_BIN, "--config", path, "--duration", "1", "--quiet"});
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
}  // namespace

TEST(RobotdConfigErrors, UnknownKeyExitsTwoNamingTheKey) {
  const auto p = run_config(replace_once(shipped_sim_config(), "  max_speed_mps: 0.6\n", "  max_speed_mps: 0.6\n  top_speed_mps: 2\n"));
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("robot.yaml:15:3: limits.top_speed_mps: unknown key"), std::string::npos) << p.err;
}

TEST(RobotdConfigErrors, NegativeRateExitsTwoNamingTheKey) {
  const auto p = run_config(replace_once(shipped_sim_config(), "control: {rate_hz: 100", "control: {rate_hz: -100"));
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("loops.control.rate_hz: -100 is out of range"), std::string::npos) << p.err;
}

TEST(RobotdConfigErrors, MissingRequiredFieldExitsTwoNamingTheKey) {
  const auto p = run_config(replace_once(shipped_sim_config(), "  wheel_separation_m: 0.45\n", ""));
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("base.wheel_separation_m: required key is missing"), std::string::npos) << p.err;
}

TEST(RobotdConfigErrors, TruncatedAndGarbageFilesExitTwo) {
  const std::string full = shipped_sim_config();
  const auto truncated = run_config(full.substr(0, full.find("limits:") + 10));
  EXPECT_EQ(truncated.exit_code, 2) << truncated.err;
  const auto garbage = run_config(std::string("\x89PNG\r\n\x1a\n\x00\x00binary", 16));
  EXPECT_EQ(garbage.exit_code, 2) << garbage.err;
  EXPECT_NE(garbage.err.find("robot.yaml"), std::string::npos) << garbage.err;
  const auto missing = run_args({ROBOTD_BIN, "--config", "/nonexistent/robot.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/robot.yaml: cannot open"), std::string::npos) << missing.err;
}

TEST(RobotdConfigErrors, BadCommandLinesExitTwo) {
  EXPECT_EQ(run_args({ROBOTD_BIN}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOTD_BIN, "--sim", "--duration", "-3"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOTD_BIN, "--sim", "--seed", "x"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOTD_BIN, "--sim", "--bogus"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOTD_BIN, "--help"}).exit_code, 0);
}
