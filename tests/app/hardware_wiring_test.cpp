// A robot file for the real robot builds a robotd with no simulator in it: no physics loop, no
// simulated sensor, no ground truth in the report; and files that would let the simulator stand
// in for a device are refused. (The run itself needs can0 and a gpiochip, which this machine lacks:
// the system is built and inspected, not started.)
#include <gtest/gtest.h>

#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/run_report.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/config_error.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
std::string hardware_file(const std::string& edit_from = "", const std::string& edit_to = "") {
  std::string cfg = test::read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  const std::string hil = "  enabled: true ";
  cfg.replace(cfg.find(hil), hil.size(), "  enabled: false");
  if (!edit_from.empty()) {
    const auto at = cfg.find(edit_from);
    EXPECT_NE(at, std::string::npos) << edit_from;
    if (at != std::string::npos) cfg.replace(at, edit_from.size(), edit_to);
  }
  const std::string path = test::make_temp_dir("hw") + "/robot.yaml";
  test::write_file(path, cfg);
  return path;
}

}  // namespace

TEST(HardwareWiring, NoSimulatorLoopRunsAndTheReportSaysThereIsNoGroundTruth) {
  const app::RobotConfig cfg = app::load_robot_config(hardware_file());
  ASSERT_TRUE(app::runs_on_hardware(cfg));
  app::RunOptions opt;
  opt.mode = app::ExecutionMode::Realtime;
  opt.print_status = false;
  app::RobotSystem sys(cfg, opt);
  std::string names;
  for (const runtime::LoopRunner* l : sys.loops()) names += std::string(l->config().name) + " ";
  EXPECT_EQ(names, "imu base_io control housekeeping ");
  EXPECT_EQ(sys.physics_runner(), nullptr);
  EXPECT_TRUE(sys.sensors().devices().empty());

  const test::Json j = test::JsonParser::parse(app::run_report_json(sys, app::RunOutcome{}));
  EXPECT_TRUE(j["hardware"].b);
  EXPECT_FALSE(j["ground_truth"].b);
  EXPECT_EQ(j["sim_physics_loop"].type, test::Json::Type::Null);
  EXPECT_EQ(j["final_goal_error_m"].type, test::Json::Type::Null);  // needs the truth
  EXPECT_EQ(j["loops"].arr.size(), 4u);
  EXPECT_EQ(j.at("base.driver").str, "cia402_wheels");
  EXPECT_EQ(j.at("safety_io.driver").str, "safety_io");
}

TEST(HardwareWiring, RealDrivesWithoutASafetySectionAreRefusedNamingTheKey) {
  const std::string path = hardware_file("safety_io:\n  driver: gpio\n", "unused_io:\n  driver: gpio\n");
  // (The renamed section is an unknown key too; drop it to see the safety message alone.)
  std::string cfg = test::read_file(path);
  cfg = cfg.substr(0, cfg.find("unused_io:")) + cfg.substr(cfg.find("limits:"));
  test::write_file(path, cfg);
  const std::string err = test::config_error_of(path);
  EXPECT_NE(err.find("safety_io: required with base.driver cia402"), std::string::npos) << err;
  const auto p = test::run_args({ROBOT_BIN, "check-config", path});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("robot.yaml:"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("safety_io"), std::string::npos) << p.err;
}

TEST(HardwareWiring, SimulatedSafetyLinesOrSensorsOnRealDrivesAreRefused) {
  EXPECT_NE(test::config_error_of(hardware_file("  driver: gpio\n", "  driver: sim\n")).find("safety_io.driver: must be gpio"), std::string::npos);
  const std::string imu = test::config_error_of(hardware_file("  imu:             # Xsens MTi\n    enabled: false", "  imu:             # Xsens MTi\n    enabled: true"));
  EXPECT_NE(imu.find("sensors.imu.enabled: a simulated imu on a robot with real drives"), std::string::npos) << imu;
}

TEST(HardwareWiring, RobotdRefusesTheSimulatedRobotFileOnTheHardwarePath) {
  const auto p = test::run_args({ROBOTD_BIN, "--config", ROBOT_SOURCE_DIR "/app/config/sim.yaml", "--duration", "1", "--quiet"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("base.driver: 'sim' is the simulated base"), std::string::npos) << p.err;
}
