// robotd on the wall clock: real threads, lateness measured, signals stop the robot cleanly.
// Functional checks only: no timing thresholds (shared, noisy machines).
#include <gtest/gtest.h>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::JsonParser;
using robot::test::run_args;
using robot::test::run_process;

TEST(RobotdRealtime, ReportsWallClockLatenessPercentiles) {
  const std::string dir = robot::test::make_temp_dir("rt");
  const auto p = run_args({ROBOTD_BIN, "--sim", "square", "--realtime", "--duration", "2", "--report", dir, "--quiet"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto j = JsonParser::parse(robot::test::read_file(dir + "/report.json"));
  EXPECT_EQ(j["mode"].str, "realtime");
  EXPECT_GT(j.at("control_loop.cycles").num, 50.0);
  for (const char* k : {"late_p50_us", "late_p99_us", "late_p999_us", "late_max_us", "step_p99_us"})
    EXPECT_TRUE(j.at("control_loop").has(k)) << k;
  EXPECT_LE(j.at("control_loop.late_p50_us").num, j.at("control_loop.late_p99_us").num);
  EXPECT_LE(j.at("control_loop.late_p99_us").num, j.at("control_loop.late_max_us").num + 1.0);
  EXPECT_GT(j.at("control_loop.late_max_us").num, 0.0);  // a real clock is never exactly on time
  EXPECT_GT(j["distance_travelled_m"].num, 0.1);           // the robot moved on real threads
}

TEST(RobotdRealtime, SigtermStopsTheRobotAndExitsZero) {
  robot::test::RunSpec spec;
  spec.argv = {ROBOTD_BIN, "--sim", "square", "--realtime", "--quiet"};
  spec.signal_when_stderr_has = "robotd: simulating";  // running, handlers long installed
  spec.signal_after_ms = 500;
  spec.signal = SIGTERM;
  const auto p = run_process(spec);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.err.find("on signal"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("zero command sent to the base"), std::string::npos) << p.err;
}

TEST(RobotdRealtime, SigintInLockstepAlsoStopsCleanly) {
  // A long lockstep run, interrupted: it must stop, report, and exit 0.
  const std::string dir = robot::test::make_temp_dir("int");
  robot::test::RunSpec spec;
  spec.argv = {ROBOTD_BIN, "--sim", "square", "--duration", "1000000", "--report", dir, "--quiet"};
  spec.signal_when_stderr_has = "robotd: simulating";
  spec.signal_after_ms = 200;
  spec.signal = SIGINT;
  const auto p = run_process(spec);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  const auto j = JsonParser::parse(robot::test::read_file(dir + "/report.json"));
  EXPECT_TRUE(j["stopped_by_signal"].b);
  EXPECT_TRUE(j["zero_command_sent_at_stop"].b);
}
