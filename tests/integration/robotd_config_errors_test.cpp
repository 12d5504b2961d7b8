// robotd --config refuses bad files with a message naming file, line and key, and exit code 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>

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

// ---- Issue 10: input limits and configuration semantics, end to end (exit 2, file:line:key). ----

namespace {
robot::test::ProcessResult check_config(const std::string& path) { return run_args({ROBOT_BIN, "check-config", path}); }

double timed_seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(RobotdConfigErrors, DevZeroAndSparseHugeFileExitTwoAtOnce) {
  robot::test::ProcessResult zero;
  const double zero_s = timed_seconds([&] { zero = check_config("/dev/zero"); });
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("/dev/zero: is not a regular file"), std::string::npos) << zero.err;
  EXPECT_LT(zero_s, 5.0);  // loosely: well under 1 s on a quiet machine

  const std::string big = robot::test::make_temp_dir("cfgbig") + "/huge.yaml";
  robot::test::write_file(big, "robot:\n");
  ASSERT_EQ(::truncate(big.c_str(), 3LL << 30), 0);
  robot::test::ProcessResult huge;
  const double huge_s = timed_seconds([&] { huge = run_args({ROBOTD_BIN, "--config", big, "--duration", "1", "--quiet"}); });
  ::unlink(big.c_str());
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find(big + ": is 3221225472 bytes, more than the 1048576-byte limit"), std::string::npos) << huge.err;
  EXPECT_LT(huge_s, 5.0);
  std::printf("check-config /dev/zero: %.3f s; robotd --config 3 GB sparse file: %.3f s\n", zero_s, huge_s);
}

TEST(RobotdConfigErrors, DirectoryExitsTwo) {
  const std::string dir = robot::test::make_temp_dir("cfgdir");
  const auto p = check_config(dir);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find(dir + ": is a directory"), std::string::npos) << p.err;
}

TEST(RobotdConfigErrors, DuplicateKeyAndSectionExitTwo) {
  const auto key = run_config(replace_once(shipped_sim_config(), "  wheel_radius_m: 0.1\n", "  wheel_radius_m: 0.1\n  wheel_radius_m: -5\n"));
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.err.find("robot.yaml:10:3: base.wheel_radius_m: duplicate key (first given at line 9"), std::string::npos) << key.err;
  const auto section = run_config(shipped_sim_config() + "base:\n  driver: sim\n");
  EXPECT_EQ(section.exit_code, 2);
  EXPECT_NE(section.err.find(": base: duplicate key (first given at line 7"), std::string::npos) << section.err;
}

TEST(RobotdConfigErrors, EmptyValueAndSecondDocumentExitTwo) {
  const auto empty = run_config(replace_once(shipped_sim_config(), "  max_speed_mps: 0.6\n", "  max_speed_mps:\n"));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("robot.yaml:14:3: limits.max_speed_mps: has no value"), std::string::npos) << empty.err;
  const auto second = run_config(shipped_sim_config() + "---\nrobot:\n  name: other\n");
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_NE(second.err.find("a second YAML document"), std::string::npos) << second.err;
}

TEST(RobotdConfigErrors, CrossFieldNonsenseExitsTwo) {
  const std::string cfg = shipped_sim_config();
  const struct {
    std::string text;
    std::string expect;
  } cases[] = {
      {replace_once(cfg, "control: {rate_hz: 100", "control: {rate_hz: 0.1"), "robot.yaml:20:3: limits.command_timeout_s: limits.command_timeout_s 0.25 s can never be met"},
      {replace_once(cfg, "  physics_rate_hz: 1000\n", "  physics_rate_hz: 10\n"), "sim.physics_rate_hz: sim.physics_rate_hz 10 is below"},
      {replace_once(cfg, "  max_speed_mps: 0.6\n", "  max_speed_mps: 10\n"), "robot.yaml:14:3: limits.max_speed_mps: limits.max_speed_mps 10 is more than the wheels"},
      {replace_once(cfg, "  max_reverse_speed_mps: 0.0\n", "  max_reverse_speed_mps: 10\n"), "robot.yaml:15:3: limits.max_reverse_speed_mps:"},
      {replace_once(replace_once(cfg, "priority: 80", "priority: 99"), "priority: 82", "priority: 99"), "loops.control.priority: 99 is the kernel's own"},
      {replace_once(cfg, "priority: 80", "priority: 50"), "loops.control.priority: loops.control.priority 50 is not above the pipelines"},
      {replace_once(cfg, "priority: 80, cpu: -1", "priority: 80, cpu: 1023"), "loops.control.cpu: CPU 1023 does not exist on this machine"},
      {replace_once(cfg, "  encoder_counts_per_rev: 16384\n", "  encoder_counts_per_rev: 16384.5\n"), "sim.encoder_counts_per_rev: '16384.5' is not an integer"},
      {replace_once(cfg, "  scenario: patrol ", "  scenario: ../../../../etc/passwd "), "robot.yaml:5:3: robot.scenario: '../../../../etc/passwd' is not a scenario name"},
      {replace_once(cfg, "  name: sim-diffbot\n", "  name: \"sim\\ndiffbot\"\n"), "robot.yaml:4:3: robot.name: 'sim\\x0adiffbot' holds a control character"},
  };
  for (const auto& c : cases) {
    const auto p = run_config(c.text);
    EXPECT_EQ(p.exit_code, 2) << c.expect;
    EXPECT_NE(p.err.find(c.expect), std::string::npos) << p.err;
  }
}

TEST(RobotdConfigErrors, BadScenarioNameExitsTwo) {
  const auto p = run_args({ROBOTD_BIN, "--sim", "../../../../etc/passwd", "--duration", "0.5", "--quiet"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("is not a scenario name"), std::string::npos) << p.err;
  const auto unknown = run_args({ROBOTD_BIN, "--sim", "no_such_scenario", "--duration", "0.5", "--quiet"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown scenario 'no_such_scenario'"), std::string::npos) << unknown.err;
}

TEST(RobotdConfigErrors, ShippedHilFileChecksClean) {
  const auto p = check_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/hil.yaml");
  EXPECT_EQ(p.exit_code, 0) << p.err;
}
