// mission.driven_on: a scenario whose drive stands for an operator's (a recorded dataset) steers
// its waypoints on the simulator's true pose (app/robotd/truth_driver.hpp); anything else than
// odometry or ground_truth, a run with no simulator and a pipeline that already steers are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
app::RobotConfig sim_robot() { return app::load_robot_config(ROBOT_SOURCE_DIR "/app/config/sim.yaml"); }

std::string scenario_file(const std::string& mission_line) {
  const std::string path = test::make_temp_dir("scn") + "/drive.yaml";
  test::write_file(path, "name: drive\nmission:\n  waypoints_m: [[5, 0]]\n" + mission_line + "world: {}\n");
  return path;
}

std::string error_of(app::RobotConfig cfg, const app::RunOptions& opt) {
  try {
    app::RobotSystem sys(cfg, opt);
  } catch (const app::ConfigError& e) {
    return e.what();
  }
  return "";
}

// The largest |y| of the true path and the true x at its end, after `seconds` of the corridor.
struct Drive {
  double max_abs_y_m = 0, final_x_m = 0;
  std::string steered_by;
};

Drive drive_corridor(app::MissionDrive on, double seconds) {
  app::RobotConfig cfg = app::load_sim_config("corridor");
  cfg.sim.seed = cfg.sim.base.seed = 1;
  cfg.mission_driven_on = on;
  // The true path does not depend on what the sensors see: none rendered, so the test stays quick.
  cfg.sensors.mono.enabled = cfg.sensors.forward.enabled = cfg.sensors.stereo.enabled = false;
  cfg.sensors.tof.enabled = cfg.sensors.imu.enabled = false;
  app::RunOptions opt;
  opt.print_status = false;
  app::RobotSystem sys(cfg, opt);
  EXPECT_EQ(sys.start_devices(), "");
  const std::atomic<bool> stop{false};
  sys.advance_lockstep(seconds, stop);
  Drive d;
  d.steered_by = sys.steering().claimed() ? sys.steering().owner() : "waypoints";
  const app::TrajectoryLog& t = sys.trajectory();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!t.at(i).has_truth) continue;
    d.max_abs_y_m = std::max(d.max_abs_y_m, std::abs(t.at(i).true_y_m));
    d.final_x_m = t.at(i).true_x_m;
  }
  sys.finish_run();
  return d;
}
}  // namespace

TEST(RobotConfig, MissionDrivenOnDefaultsToOdometryAndTakesGroundTruth) {
  app::RobotConfig cfg = sim_robot();
  EXPECT_EQ(cfg.mission_driven_on, app::MissionDrive::Odometry);
  app::apply_scenario(cfg, scenario_file(""));
  EXPECT_EQ(cfg.mission_driven_on, app::MissionDrive::Odometry);
  const std::string file = scenario_file("  driven_on: ground_truth\n");
  app::apply_scenario(cfg, file);
  EXPECT_EQ(cfg.mission_driven_on, app::MissionDrive::GroundTruth);
  EXPECT_EQ(cfg.mission_driven_on_file, file);
  app::apply_scenario(cfg, scenario_file("  driven_on: odometry\n"));
  EXPECT_EQ(cfg.mission_driven_on, app::MissionDrive::Odometry);
  // The shipped corridor datasets and the obstacle-stop run drive on the truth (an operator);
  // corridor_blocked_autonomous steers on odometry.
  EXPECT_EQ(app::load_sim_config("corridor").mission_driven_on, app::MissionDrive::GroundTruth);
  EXPECT_EQ(app::load_sim_config("corridor_clean").mission_driven_on, app::MissionDrive::GroundTruth);
  EXPECT_EQ(app::load_sim_config("corridor_blocked").mission_driven_on, app::MissionDrive::GroundTruth);
  EXPECT_EQ(app::load_sim_config("corridor_blocked_autonomous").mission_driven_on, app::MissionDrive::Odometry);
}

TEST(RobotConfig, MissionDrivenOnAnythingElseIsAnErrorNamingTheKey) {
  app::RobotConfig cfg = sim_robot();
  try {
    app::apply_scenario(cfg, scenario_file("  driven_on: truth\n"));
    FAIL() << "driven_on: truth was accepted";
  } catch (const app::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mission.driven_on"), std::string::npos) << what;
    EXPECT_NE(what.find("'truth' is not one of: odometry, ground_truth"), std::string::npos) << what;
  }
}

TEST(RobotdSimTruthDriver, RefusedWithoutASimulatorAndWhenAPipelineSteers) {
  app::RunOptions opt;
  opt.print_status = false;
  // The real robot (hil.yaml without its twins, as hardware_wiring_test): no simulator, no truth.
  std::string text = test::read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  const std::string hil_on = "  enabled: true ";
  text.replace(text.find(hil_on), hil_on.size(), "  enabled: false");
  const std::string robot_file = test::make_temp_dir("hw") + "/robot.yaml";
  test::write_file(robot_file, text);
  app::RobotConfig hw = app::load_robot_config(robot_file);
  ASSERT_TRUE(app::runs_on_hardware(hw));
  hw.mission_driven_on = app::MissionDrive::GroundTruth;
  opt.mode = app::ExecutionMode::Realtime;
  std::string what = error_of(hw, opt);
  EXPECT_NE(what.find("mission.driven_on: ground_truth steers the mission on the simulator's true pose"), std::string::npos) << what;
  opt.mode = app::ExecutionMode::Lockstep;

  // The teacher of a teach run already steers: the scenario's key must say so, not lose silently.
  app::RobotConfig teach = app::load_sim_config("teach_repeat");
  teach.teach_map_dir = test::make_temp_dir("teach") + "/map";
  teach.mission_driven_on = app::MissionDrive::GroundTruth;
  what = error_of(teach, opt);
  EXPECT_NE(what.find("mission.driven_on"), std::string::npos) << what;
  EXPECT_NE(what.find("the teach_repeat pipeline already steers the robot"), std::string::npos) << what;
}

TEST(RobotdSimTruthDriver, CorridorDrivenOnGroundTruthStaysOnItsAxis) {
  // Seed 1: on odometry the wheel errors curve the path into the corridor's wall (1.5 m away).
  const Drive truth = drive_corridor(app::MissionDrive::GroundTruth, 15);
  const Drive odom = drive_corridor(app::MissionDrive::Odometry, 15);
  EXPECT_EQ(truth.steered_by, "mission_on_ground_truth");
  EXPECT_EQ(odom.steered_by, "waypoints");
  EXPECT_LT(truth.max_abs_y_m, 0.3);
  EXPECT_GT(truth.final_x_m, 6.0);  // 15 s at up to 0.6 m/s: it drove, not just stayed on the axis
  EXPECT_GT(odom.max_abs_y_m, 2.0 * truth.max_abs_y_m) << "odometry " << odom.max_abs_y_m << " m, truth " << truth.max_abs_y_m << " m";
  EXPECT_GT(odom.max_abs_y_m, 0.5);
}
