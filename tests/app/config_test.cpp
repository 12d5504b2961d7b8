#include <gtest/gtest.h>

#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/world_builder.hpp"
#include "tests/support/run_process.hpp"

using robot::app::ConfigError;
using robot::app::load_robot_config;

namespace {
const char* kMinimal =
    "robot:\n"
    "  name: test-bot\n"
    "base:\n"
    "  driver: sim\n"
    "  wheel_radius_m: 0.1\n"
    "  wheel_separation_m: 0.4\n"
    "limits:\n"
    "  max_speed_mps: 0.5\n"
    "  max_yaw_rate_radps: 1.0\n";

std::string write_config(const std::string& text) {
  static int n = 0;
  const std::string dir = robot::test::make_temp_dir("cfg");
  const std::string path = dir + "/robot" + std::to_string(++n) + ".yaml";
  robot::test::write_file(path, text);
  return path;
}

// Loads text expecting a ConfigError; returns its message.
std::string config_error(const std::string& text) {
  const std::string path = write_config(text);
  try {
    load_robot_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}
}  // namespace

TEST(RobotConfig, MinimalFileLoadsWithDefaults) {
  const auto cfg = load_robot_config(write_config(kMinimal));
  EXPECT_EQ(cfg.robot_name, "test-bot");
  EXPECT_DOUBLE_EQ(cfg.base.wheel_separation_m, 0.4);
  EXPECT_DOUBLE_EQ(cfg.control_loop.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(cfg.odometry.wheel_separation_m, 0.4);  // geometry shared with odometry
}

TEST(RobotConfig, ShippedSimConfigAndScenariosLoad) {
  auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  robot::app::apply_scenario(cfg, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/square.yaml");
  EXPECT_EQ(cfg.scenario, "square");
  EXPECT_EQ(cfg.waypoints.size(), 5u);
  robot::app::apply_scenario(cfg, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/estop.yaml");
  EXPECT_EQ(cfg.sim.estop_events.size(), 1u);
}

TEST(RobotConfig, EveryShippedScenarioLoadsAndBuildsItsWorld) {
  for (const char* name : {"square", "estop", "corridor", "follow", "teach_repeat", "teach_repeat_repeat", "tof_square", "arm", "patrol"}) {
    auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
    robot::app::apply_scenario(cfg, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/" + name + ".yaml");
    EXPECT_EQ(cfg.scenario, name);
    const robot::render::Scene scene = robot::sim::build_world(cfg.world);
    const robot::sim::Actors actors(cfg.world);
    if (std::string(name) != "square" && std::string(name) != "estop") {
      EXPECT_GT(scene.rects.size() + actors.max_rects(), 5u) << name;
    }
  }
}

TEST(RobotConfig, ScenarioWorldErrorsNameTheKey) {
  const std::string path = robot::test::make_temp_dir("scn") + "/bad.yaml";
  robot::test::write_file(path,
                          "name: bad\nmission:\n  waypoints_m: [[1, 0]]\nworld:\n  textures:\n    a: {procedural: {seed: 1}}\n"
                          "  walls:\n    - {from_m: [0, 0], to_m: [1, 0], texture: b}\n");
  auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  try {
    robot::app::apply_scenario(cfg, path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.walls[0].texture: texture 'b' is not defined"), std::string::npos) << e.what();
  }
}

TEST(RobotConfig, UnknownKeyIsNamedWithItsLine) {
  const std::string msg = config_error(std::string(kMinimal) + "  max_sped_mps: 3\n");
  EXPECT_NE(msg.find("limits.max_sped_mps"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":10:"), std::string::npos) << msg;  // line 10 of the file
}

TEST(RobotConfig, UnknownSectionIsRejected) {
  const std::string msg = config_error(std::string(kMinimal) + "lasers:\n  count: 2\n");
  EXPECT_NE(msg.find("lasers: unknown key"), std::string::npos) << msg;
}

TEST(RobotConfig, NegativeRateIsOutOfRange) {
  const std::string msg = config_error(std::string(kMinimal) + "loops:\n  control:\n    rate_hz: -5\n");
  EXPECT_NE(msg.find("loops.control.rate_hz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":12:"), std::string::npos) << msg;
}

TEST(RobotConfig, MissingRequiredFieldIsNamed) {
  std::string text = kMinimal;
  text.replace(text.find("  wheel_radius_m: 0.1\n"), 22, "");
  const std::string msg = config_error(text);
  EXPECT_NE(msg.find("base.wheel_radius_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("required"), std::string::npos) << msg;
}

TEST(RobotConfig, WrongTypesAndSyntaxAreErrors) {
  std::string text = kMinimal;
  text.replace(text.find("0.5"), 3, "fast");
  EXPECT_NE(config_error(text).find("'fast' is not a number"), std::string::npos);
  EXPECT_NE(config_error("robot: [unclosed\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(config_error("").find("empty"), std::string::npos);
  EXPECT_NE(config_error("- a\n- b\n").find("mapping"), std::string::npos);
  std::string nan = kMinimal;
  nan.replace(nan.find("0.5"), 3, ".nan");
  EXPECT_NE(config_error(nan).find("finite"), std::string::npos);
}

TEST(RobotConfig, UnavailableDriverIsAConfigError) {
  std::string text = kMinimal;
  text.replace(text.find("driver: sim"), 11, "driver: canopen");
  const std::string msg = config_error(text);
  EXPECT_NE(msg.find("base.driver"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'canopen' is not one of: sim, cia402"), std::string::npos) << msg;
}

TEST(RobotConfig, MissingFileIsAConfigError) {
  try {
    load_robot_config("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml: cannot open"), std::string::npos);
  }
}
