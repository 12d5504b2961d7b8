// robotd with its real drivers against hal_sim's twins (app/config/hil.yaml): the CiA 402 master
// on a CAN socketpair, the Xsens driver on a pty, the safety lines on emulated GPIO. Wall clock,
// real threads: the mission of `--sim square`, and the drivers' counters in the report.
#include <gtest/gtest.h>

#include "tests/support/allocation_counting.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::Json;
using robot::test::JsonParser;

TEST(RobotdHil, RealDriversAgainstTwinsCompleteTheMission) {
  const std::string dir = robot::test::make_temp_dir("hil");
  const auto proc = robot::test::run_args(
      {ROBOTD_BIN, "--config", ROBOT_SOURCE_DIR "/app/config/hil.yaml", "--duration", "30", "--report", dir, "--quiet"});
  ASSERT_EQ(proc.exit_code, 0) << proc.err;
  const std::string text = robot::test::read_file(dir + "/report.json");
  ASSERT_FALSE(text.empty());
  const Json j = JsonParser::parse(text);
  EXPECT_EQ(j["mode"].str, "realtime");
  EXPECT_TRUE(j["hil"].b);
  EXPECT_TRUE(j.at("mission.complete").b) << text;
  EXPECT_LT(j["final_goal_error_m"].num, 0.15) << text;
  EXPECT_EQ(j.at("base.driver").str, "cia402_wheels");
  EXPECT_GT(j.at("base.sync_sent").num, 2500.0);  // 100 Hz for 30 s, less start-up
  EXPECT_EQ(j.at("base.tpdo_missed").num, 0.0);
  EXPECT_EQ(j.at("base.faults").num, 0.0);
  EXPECT_EQ(j.at("imu.driver").str, "xsens_mti");
  EXPECT_GT(j.at("imu.samples").num, 2500.0);  // 100 Hz
  EXPECT_EQ(j.at("imu.checksum_errors").num, 0.0);
  EXPECT_EQ(j.at("safety_io.driver").str, "safety_io");
  ROBOT_CHECK_ALLOCATION_COUNTING(j.at("allocation_counting.active").b, j.at("allocation_counting.counts_malloc").b);
  EXPECT_EQ(j.at("control_loop.allocations_after_warmup").num, 0.0);
  EXPECT_EQ(j.at("base_io_loop.allocations_after_warmup").num, 0.0);
  EXPECT_EQ(j.at("imu_loop.allocations_after_warmup").num, 0.0);
  EXPECT_TRUE(j["zero_command_sent_at_stop"].b);
}

// The scenario's e-stop press reaches robotd through the emulated GPIO line and the real SafetyIo
// driver: one debounced press, the supervisor latches, the robot stays stopped.
TEST(RobotdHil, ScenarioEStopOnTheGpioLineLatchesTheStop) {
  const std::string dir = robot::test::make_temp_dir("hilestop");
  std::string cfg = robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  const std::string from = "scenario: square";
  ASSERT_NE(cfg.find(from), std::string::npos);
  cfg.replace(cfg.find(from), from.size(), "scenario: estop");
  robot::test::write_file(dir + "/hil_estop.yaml", cfg);
  const auto proc = robot::test::run_args({ROBOTD_BIN, "--config", dir + "/hil_estop.yaml", "--duration", "10", "--report", dir, "--quiet"});
  ASSERT_EQ(proc.exit_code, 0) << proc.err;
  const Json j = JsonParser::parse(robot::test::read_file(dir + "/report.json"));
  EXPECT_EQ(j.at("safety_io.estop_presses").num, 1.0);
  EXPECT_EQ(j.at("safety.estops").num, 1.0);
  EXPECT_EQ(j.at("safety.state").str, "estop_latched");
  EXPECT_FALSE(j.at("mission.complete").b);
  EXPECT_LT(j["distance_travelled_m"].num, 3.3);  // pressed at 5 s at up to 0.6 m/s, then it stayed
  // From the press (as the control loop saw the line) to both wheels still: the drives ramp to zero
  // and the motor-enable output cuts the power at once; the base brakes within its 20 rad/s^2.
  const double stop_s = j.at("safety.estop_to_standstill_s").num;
  std::printf("[ hil estop ] press to standstill %.3f s at %.2f m/s\n", stop_s, j.at("safety.estop_speed_mps").num);
  EXPECT_GT(j.at("safety.estop_speed_mps").num, 0.3);  // it was driving
  EXPECT_GT(stop_s, 0.0);
  EXPECT_LE(stop_s, 0.5);
  EXPECT_FALSE(j.at("safety.motor_enable").b);
  EXPECT_EQ(j.at("safety.motor_enable_drops").num, 1.0);
}

// The same robot file without `hil.enabled` opens the real CAN interface: on a machine without it
// robotd says which interface and how to bring it up, and exits 1 (a runtime fault, not a config error).
TEST(RobotdHil, WithoutHilAMissingCanInterfaceIsAClearRuntimeFault) {
  const std::string dir = robot::test::make_temp_dir("hw");
  std::string cfg = robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  const std::string from = "enabled: true";
  ASSERT_NE(cfg.find(from), std::string::npos);
  cfg.replace(cfg.find(from), from.size(), "enabled: false");
  const std::string iface = "interface: can0";
  ASSERT_NE(cfg.find(iface), std::string::npos);
  cfg.replace(cfg.find(iface), iface.size(), "interface: robotdtest9");  // no such interface anywhere
  // (The GPIO chip is opened after the bus, so the bus is what fails here.)
  robot::test::write_file(dir + "/robot.yaml", cfg);
  const auto proc = robot::test::run_args({ROBOTD_BIN, "--config", dir + "/robot.yaml", "--duration", "2", "--quiet"});
  EXPECT_EQ(proc.exit_code, 1);
  EXPECT_NE(proc.err.find("CAN interface 'robotdtest9' cannot be opened"), std::string::npos) << proc.err;
}
