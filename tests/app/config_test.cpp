#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/robotd/sim_config.hpp"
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

TEST(RobotConfig, PeopleYieldToTheRobotUnlessTheScenarioSaysNot) {
  const std::string dir = robot::test::make_temp_dir("scn");
  const std::string head = "name: people\nmission:\n  waypoints_m: [[1, 0]]\nworld:\n  textures:\n    a: {procedural: {seed: 1}}\n  people:\n";
  robot::test::write_file(dir + "/ok.yaml", head + "    - {texture: a, path_m: [[0, 0], [1, 0]]}\n"
                                                   "    - {texture: a, path_m: [[0, 0], [1, 0]], yields_to_robot: false, personal_space_m: 1.2}\n");
  auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  robot::app::apply_scenario(cfg, dir + "/ok.yaml");
  ASSERT_EQ(cfg.world.people.size(), 2u);
  EXPECT_TRUE(cfg.world.people[0].yields_to_robot);
  EXPECT_DOUBLE_EQ(cfg.world.people[0].personal_space_m, 0.5);
  EXPECT_FALSE(cfg.world.people[1].yields_to_robot);
  EXPECT_DOUBLE_EQ(cfg.world.people[1].personal_space_m, 1.2);
  // A negative or room-sized personal space is an error naming the key.
  for (const char* bad : {"-0.1", "4", ".nan"}) {
    robot::test::write_file(dir + "/bad.yaml", head + "    - {texture: a, path_m: [[0, 0], [1, 0]], personal_space_m: " + bad + "}\n");
    auto c = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
    try {
      robot::app::apply_scenario(c, dir + "/bad.yaml");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("world.people[0].personal_space_m"), std::string::npos) << e.what();
    }
  }
}

TEST(RobotConfig, AScenarioThatExtendsAnotherAddsBoxesToItsWorld) {
  auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  robot::app::apply_scenario(cfg, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/teach_repeat_repeat.yaml");
  const std::size_t inherited = cfg.world.boxes.size();
  auto blocked = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  robot::app::apply_scenario(blocked, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/teach_repeat_repeat_blocked.yaml");
  ASSERT_EQ(blocked.world.boxes.size(), inherited + 1);  // the buildings kept, the box added
  EXPECT_DOUBLE_EQ(blocked.world.boxes.back().centre_m[0], 12.0);
  // Only on top of an inherited world, and with the inherited textures.
  const std::string dir = robot::test::make_temp_dir("scn");
  const std::string box = "world_additions:\n  boxes:\n    - {centre_m: [1, 0], size_m: [0.5, 0.5, 0.5], texture: ";
  const std::pair<std::string, std::string> bad[] = {
      {"name: a\nmission:\n  waypoints_m: [[1, 0]]\n" + box + "cart}\n", "only a scenario that extends another"},
      {"name: b\nextends: teach_repeat_repeat\n" + box + "nope}\n", "world_additions.boxes[0].texture: texture 'nope' is not defined"},
      // A box of no or negative size would never be touched.
      {"name: c\nextends: teach_repeat_repeat\nworld_additions:\n  boxes:\n    - {centre_m: [1, 0], size_m: [-0.5, 0.5, 0.5], texture: cart}\n",
       "world_additions.boxes[0].size_m[0]: -0.5 is out of range"}};
  for (const auto& [text, why] : bad) {
    robot::test::write_file(dir + "/teach_repeat_repeat.yaml", robot::test::read_file(std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/teach_repeat_repeat.yaml"));
    robot::test::write_file(dir + "/teach_repeat.yaml", robot::test::read_file(std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/teach_repeat.yaml"));
    robot::test::write_file(dir + "/bad.yaml", text);
    auto c = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
    try {
      robot::app::apply_scenario(c, dir + "/bad.yaml");
      ADD_FAILURE() << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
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

// ---- Input limits (issue 10): refused before a byte is read, the file named. ----

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string load_error(const std::string& path) {
  try {
    load_robot_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return {};
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

bool has(const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; }
}  // namespace

TEST(RobotConfigLimits, DevZeroIsRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = load_error("/dev/zero");
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_TRUE(has(msg, "/dev/zero: is not a regular file")) << msg;
}

TEST(RobotConfigLimits, SparseThreeGigabyteFileIsRefusedBeforeReading) {
  const std::string path = robot::test::make_temp_dir("big") + "/huge.yaml";
  { std::ofstream(path) << "robot:\n"; }
  ASSERT_EQ(::truncate(path.c_str(), 3LL << 30), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = load_error(path);
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_TRUE(has(msg, path + ": is 3221225472 bytes, more than the 1048576-byte limit")) << msg;
  ::unlink(path.c_str());
}

TEST(RobotConfigLimits, LimitComesFromTheEnvironment) {
  const std::string path = write_config(std::string(kMinimal) + "# " + std::string(3000, 'x') + "\n");
  ::setenv("ROBOT_CONFIG_MAX_BYTES", "2048", 1);
  const std::string msg = load_error(path);
  ::setenv("ROBOT_CONFIG_MAX_BYTES", "many", 1);
  const std::string bad = load_error(path);
  ::unsetenv("ROBOT_CONFIG_MAX_BYTES");
  EXPECT_TRUE(has(msg, "more than the 2048-byte limit")) << msg;
  EXPECT_TRUE(has(bad, "ROBOT_CONFIG_MAX_BYTES: 'many' is not a byte count")) << bad;
  EXPECT_NO_THROW(load_robot_config(path));
}

TEST(RobotConfigLimits, DirectoryAndFifoAreRefused) {
  const std::string dir = robot::test::make_temp_dir("cfgdir");
  EXPECT_TRUE(has(load_error(dir), dir + ": is a directory")) << load_error(dir);
  const std::string fifo = dir + "/robot.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = load_error(fifo);  // never waits for a writer
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_TRUE(has(msg, fifo + ": is not a regular file")) << msg;
}

TEST(RobotConfigLimits, LongWaypointListIsBounded) {
  std::string pts;
  for (int i = 0; i < 1001; ++i) pts += (i ? ", [" : "[") + std::to_string(i) + ", 0]";
  const std::string msg = config_error(std::string(kMinimal) + "mission:\n  waypoints_m: [" + pts + "]\n");
  EXPECT_TRUE(has(msg, ":11:16: mission.waypoints_m: has 1001 points, at most 1000 allowed")) << msg;
}

// ---- What yaml-cpp lets through: duplicates, empty values, a second document. ----

TEST(RobotConfigSemantics, DuplicateKeyIsAnError) {
  const std::string msg = config_error(replaced(kMinimal, "  wheel_radius_m: 0.1\n", "  wheel_radius_m: 0.1\n  wheel_radius_m: -5\n"));
  EXPECT_TRUE(has(msg, ":6:3: base.wheel_radius_m: duplicate key (first given at line 5")) << msg;
}

TEST(RobotConfigSemantics, DuplicateSectionIsAnError) {
  const std::string msg = config_error(std::string(kMinimal) + "base:\n  driver: sim\n");
  EXPECT_TRUE(has(msg, ":10:1: base: duplicate key (first given at line 3")) << msg;
}

TEST(RobotConfigSemantics, EmptyValueIsAnError) {
  const std::string msg = config_error(replaced(kMinimal, "max_speed_mps: 0.5", "max_speed_mps:"));
  EXPECT_TRUE(has(msg, ":8:3: limits.max_speed_mps: has no value")) << msg;
  const std::string section = config_error(std::string(kMinimal) + "controller:\n");
  EXPECT_TRUE(has(section, ":10:1: controller: has no value")) << section;
}

TEST(RobotConfigSemantics, SecondDocumentIsAnError) {
  const std::string msg = config_error(std::string(kMinimal) + "---\nrobot:\n  name: other\n");
  EXPECT_TRUE(has(msg, ":10:1: a second YAML document")) << msg;
  EXPECT_TRUE(has(config_error(std::string(kMinimal) + "---\n"), ":10:1: a second YAML document"));
  EXPECT_NO_THROW(load_robot_config(write_config(std::string("---\n") + kMinimal)));  // one document, marked
}

// ---- Cross-field checks: each value in range, the robot still unable to work. ----

TEST(RobotConfigSemantics, CommandTimeoutShorterThanTheLoopsCanMeet) {
  const std::string slow = config_error(std::string(kMinimal) + "  command_timeout_s: 0.25\nloops:\n  control: {rate_hz: 0.1}\n");
  EXPECT_TRUE(has(slow, ":10:3: limits.command_timeout_s: limits.command_timeout_s 0.25 s can never be met with a control loop at 0.1 Hz")) << slow;
  const std::string short_timeout = config_error(std::string(kMinimal) + "  command_timeout_s: 0.005\n");
  EXPECT_TRUE(has(short_timeout, "limits.command_timeout_s: limits.command_timeout_s 0.005 s can never be met")) << short_timeout;
  // Given only the rate, the message points at the rate.
  const std::string rate = config_error(std::string(kMinimal) + "loops:\n  control: {rate_hz: 1}\n");
  EXPECT_TRUE(has(rate, ":11:13: loops.control.rate_hz: limits.command_timeout_s 0.3 s can never be met")) << rate;
}

TEST(RobotConfigSemantics, PhysicsSlowerThanControlIsAnError) {
  const std::string msg = config_error(std::string(kMinimal) +
                                       "loops:\n  control: {rate_hz: 1000}\n  base_io: {rate_hz: 1000}\nsim:\n  physics_rate_hz: 10\n");
  EXPECT_TRUE(has(msg, ":14:3: sim.physics_rate_hz: sim.physics_rate_hz 10 is below the control and base I/O loops' 1000 Hz")) << msg;
}

TEST(RobotConfigSemantics, SpeedLimitsBeyondTheWheelsAreErrors) {
  std::string slow_wheels = replaced(kMinimal, "  wheel_radius_m: 0.1\n", "  wheel_radius_m: 0.01\n  max_wheel_rate_radps: 0.1\n");
  slow_wheels = replaced(slow_wheels, "max_speed_mps: 0.5", "max_speed_mps: 10");
  const std::string msg = config_error(slow_wheels);
  EXPECT_TRUE(has(msg, ":9:3: limits.max_speed_mps: limits.max_speed_mps 10 is more than the wheels can reach")) << msg;
  EXPECT_TRUE(has(msg, "= 0.001 m/s")) << msg;
  const std::string yaw = config_error(replaced(kMinimal, "max_yaw_rate_radps: 1.0", "max_yaw_rate_radps: 20"));
  EXPECT_TRUE(has(yaw, ":9:3: limits.max_yaw_rate_radps:")) << yaw;
  EXPECT_TRUE(has(yaw, "= 6 rad/s")) << yaw;  // 2 x 12 x 0.1 / 0.4
  const std::string safety = config_error(std::string(kMinimal) + "  safety_max_speed_mps: 0.3\n");
  EXPECT_TRUE(has(safety, "limits.safety_max_speed_mps: limits.safety_max_speed_mps 0.3 is below max_speed_mps 0.5")) << safety;
}

TEST(RobotConfigSemantics, ReverseFasterThanForwardIsAnError) {
  const std::string msg = config_error(std::string(kMinimal) + "  max_reverse_speed_mps: 10\n");
  EXPECT_TRUE(has(msg, ":10:3: limits.max_reverse_speed_mps: limits.max_reverse_speed_mps 10 is more than the forward limit")) << msg;
}

TEST(RobotConfigSemantics, LoopPrioritiesMustBeOrdered) {
  const std::string top = config_error(std::string(kMinimal) + "loops:\n  control: {priority: 99}\n  base_io: {priority: 99}\n");
  EXPECT_TRUE(has(top, ":11:13: loops.control.priority: 99 is the kernel's own")) << top;
  const std::string control = config_error(std::string(kMinimal) + "loops:\n  control: {priority: 70}\n");
  EXPECT_TRUE(has(control, ":11:13: loops.control.priority: loops.control.priority 70 is not above the pipelines")) << control;
  const std::string hk = config_error(std::string(kMinimal) + "loops:\n  housekeeping: {priority: 75}\n");
  EXPECT_TRUE(has(hk, ":11:18: loops.housekeeping.priority: loops.housekeeping.priority 75 is not below the pipelines")) << hk;
  const std::string base = config_error(std::string(kMinimal) + "loops:\n  control: {priority: 0}\n  base_io: {priority: 0}\n");
  EXPECT_TRUE(has(base, ":12:13: loops.base_io.priority: loops.base_io.priority 0 is not above the pipelines")) << base;
  // Equal control and base I/O priorities are fine.
  EXPECT_NO_THROW(load_robot_config(write_config(std::string(kMinimal) + "loops:\n  control: {priority: 90}\n  base_io: {priority: 90}\n")));
}

TEST(RobotConfigSemantics, PipelinesRunBelowDeviceIoAndAboveHousekeeping) {
  // Default: normal scheduling for pipelines and housekeeping, under every SCHED_FIFO loop.
  const auto def = load_robot_config(write_config(kMinimal));
  EXPECT_EQ(def.pipelines.priority, 0);
  EXPECT_EQ(def.pipelines.cpu, -1);
  const std::string high = config_error(std::string(kMinimal) + "loops:\n  pipelines: {priority: 78}\n");
  EXPECT_TRUE(has(high, ":11:15: loops.pipelines.priority: loops.pipelines.priority 78 is not below the IMU loop")) << high;
  const std::string hk = config_error(std::string(kMinimal) + "loops:\n  pipelines: {priority: 20}\n  housekeeping: {priority: 20}\n");
  EXPECT_TRUE(has(hk, ":12:18: loops.housekeeping.priority: loops.housekeeping.priority 20 is not below the pipelines (loops.pipelines.priority 20)"))
      << hk;
  const std::string rate = config_error(std::string(kMinimal) + "loops:\n  pipelines: {rate_hz: 10}\n");
  EXPECT_TRUE(has(rate, "loops.pipelines.rate_hz: unknown key")) << rate;
  const auto rt = load_robot_config(write_config(std::string(kMinimal) + "loops:\n  pipelines: {priority: 30, cpu: 0}\n  housekeeping: {priority: 10}\n"));
  EXPECT_EQ(rt.pipelines.priority, 30);
  EXPECT_EQ(rt.pipelines.cpu, 0);
}

TEST(RobotConfigSemantics, CpuThatDoesNotExistIsAnError) {
  const std::string msg = config_error(std::string(kMinimal) + "loops:\n  control: {cpu: 1023}\n");
  EXPECT_TRUE(has(msg, ":11:13: loops.control.cpu: CPU 1023 does not exist on this machine")) << msg;
  const long cpus = ::sysconf(_SC_NPROCESSORS_CONF);
  EXPECT_NO_THROW(load_robot_config(write_config(std::string(kMinimal) + "loops:\n  control: {cpu: " + std::to_string(cpus - 1) + "}\n")));
}

TEST(RobotConfigSemantics, FractionalCountsAreErrors) {
  const std::string enc = config_error(std::string(kMinimal) + "sim:\n  encoder_counts_per_rev: 1000.5\n");
  EXPECT_TRUE(has(enc, "sim.encoder_counts_per_rev: '1000.5' is not an integer")) << enc;
  const std::string can = config_error(std::string(kMinimal) + "canopen:\n  counts_per_motor_rev: 4096.5\n");
  EXPECT_TRUE(has(can, "canopen.counts_per_motor_rev: '4096.5' is not an integer")) << can;
}

TEST(RobotConfigSemantics, ScenarioNamesStayInTheScenarioFolder) {
  const std::string msg = config_error(replaced(kMinimal, "  name: test-bot\n", "  name: test-bot\n  scenario: ../../../../etc/passwd\n"));
  EXPECT_TRUE(has(msg, ":3:3: robot.scenario: '../../../../etc/passwd' is not a scenario name")) << msg;
  for (const char* bad : {"../../../../etc/passwd", "/etc/passwd", "square.yaml", "a b", ".."}) {
    try {
      robot::app::load_sim_config(bad);
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(has(e.what(), "is not a scenario name")) << e.what();
    }
  }
  try {
    robot::app::load_sim_config("no_such_scenario");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(has(e.what(), "unknown scenario 'no_such_scenario'")) << e.what();
  }
}

TEST(RobotConfigSemantics, ControlCharactersInTheNameAreErrors) {
  const std::string nl = config_error(replaced(kMinimal, "name: test-bot", "name: \"test\\nbot\""));
  EXPECT_TRUE(has(nl, ":2:3: robot.name: 'test\\x0abot' holds a control character at position 4")) << nl;
  const std::string nul = config_error(replaced(kMinimal, "name: test-bot", "name: \"test\\0bot\""));
  EXPECT_TRUE(has(nul, ":2:9: robot.name: contains a NUL character")) << nul;
}

TEST(RobotConfigSemantics, ScenarioSpeedBeyondTheWheelsIsNamedInTheScenario) {
  const std::string path = robot::test::make_temp_dir("scn") + "/fast.yaml";
  robot::test::write_file(path, "name: fast\nmission:\n  waypoints_m: [[1, 0]]\nlimits:\n  max_speed_mps: 5\n");
  auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  try {
    robot::app::apply_scenario(cfg, path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(has(e.what(), path + ":5:3: limits.max_speed_mps: limits.max_speed_mps 5 is more than the wheels")) << e.what();
  }
}

TEST(RobotConfigSemantics, EveryShippedFileLoads) {
  EXPECT_NO_THROW(load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/hil.yaml"));
  // Every file of the scenario folder, so that a new scenario is covered the day it lands.
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  for (const char* name : {"follow_blocked", "follow_stop_turn", "teach_repeat_repeat_offset", "teach_repeat_repeat_fast"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  for (const std::string& name : names) EXPECT_NO_THROW(robot::app::load_sim_config(name)) << name;
}

TEST(RobotConfigSemantics, ScenarioMayStandForAFasterSimulatedBase) {
  const auto fast = robot::app::load_sim_config("teach_repeat_repeat_fast");
  EXPECT_DOUBLE_EQ(fast.base.max_wheel_rate_radps, 24.0);
  EXPECT_DOUBLE_EQ(fast.sim.base.model.max_wheel_rate_radps, 30.0);  // the simulated drives saturate 25 % above
  EXPECT_DOUBLE_EQ(fast.odometry.max_wheel_step_rad, 48.0);
  EXPECT_DOUBLE_EQ(fast.limits.max_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(robot::app::load_sim_config("teach_repeat_repeat").base.max_wheel_rate_radps, 12.0);

  const std::string dir = robot::test::make_temp_dir("scn");
  auto fails = [&](const std::string& text, const std::string& robot_file) {
    const std::string path = dir + "/base.yaml";
    robot::test::write_file(path, text);
    auto cfg = load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/" + robot_file);
    try {
      robot::app::apply_scenario(cfg, path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return std::string();
  };
  const std::string head = "name: b\nmission:\n  waypoints_m: [[1, 0]]\n";
  const std::string range = fails(head + "base:\n  max_wheel_rate_radps: 0\n", "sim.yaml");
  EXPECT_TRUE(has(range, dir + "/base.yaml:5:25: base.max_wheel_rate_radps: 0 is out of range")) << range;
  const std::string slow = fails(head + "base:\n  max_wheel_rate_radps: 5\n", "sim.yaml");  // 0.5 m/s under sim.yaml's 0.6 m/s limit
  EXPECT_TRUE(has(slow, ":5:3: base.max_wheel_rate_radps: limits.max_speed_mps 0.6 is more than the wheels can reach")) << slow;
  const std::string other = fails(head + "base:\n  wheel_radius_m: 0.2\n", "sim.yaml");  // geometry stays the robot file's
  EXPECT_TRUE(has(other, "base.wheel_radius_m: unknown key")) << other;
  const std::string hil = fails(head + "base:\n  max_wheel_rate_radps: 24\n", "hil.yaml");
  EXPECT_TRUE(has(hil, ":4:1: base: a scenario may change only the simulated base")) << hil;
}

TEST(RobotConfigSemantics, DriveIdentityKeysTakeHexAndRefuseMoreThan32Bits) {
  const auto cfg = load_robot_config(write_config(std::string(kMinimal) + "canopen:\n  vendor_id: 0x000000FB\n  product_code: 0x61500000\n"));
  EXPECT_EQ(cfg.drivers.wheels.vendor_id, 0xFBu);
  EXPECT_EQ(cfg.drivers.wheels.product_code, 0x61500000u);
  const auto def = load_robot_config(write_config(kMinimal));
  EXPECT_EQ(def.drivers.wheels.vendor_id, 0x52425444u);  // the hal_sim twins'
  const std::string big = config_error(std::string(kMinimal) + "canopen:\n  vendor_id: 0x100000000\n");
  EXPECT_TRUE(has(big, "canopen.vendor_id: 0x100000000 is out of range")) << big;
}
