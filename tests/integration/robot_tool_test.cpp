#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <sstream>

#include <csignal>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::JsonParser;
using robot::test::last_line;
using robot::test::run_args;
using robot::test::run_process;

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

// Every subcommand the usage lists is built in (a build option once dropped `reconstruct` while its
// usage line stayed): each, given a flag nobody has, refuses the flag, not the subcommand.
TEST(RobotTool, EverySubcommandTheUsageListsExists) {
  const auto usage = run_args({ROBOT_BIN});
  std::istringstream in(usage.out + usage.err);
  std::string line;
  std::set<std::string> names;
  while (std::getline(in, line)) {
    if (line.size() < 3 || line[0] != ' ' || line[1] != ' ' || !std::islower(static_cast<unsigned char>(line[2]))) continue;
    names.insert(line.substr(2, line.find(' ', 2) - 2));
  }
  for (const char* expected : {"sim", "info", "replay", "reconstruct", "track-arm", "diff", "homography", "teach"})
    EXPECT_EQ(names.count(expected), 1u) << expected << " is not in the usage:\n" << usage.out << usage.err;
  for (const std::string& name : names) {
    const auto p = run_args({ROBOT_BIN, name, "--no-such-flag-anywhere"});
    EXPECT_EQ(p.err.find("unknown subcommand"), std::string::npos) << name << ": " << p.err;
    EXPECT_NE(p.exit_code, 0) << name;
  }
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
  spec.signal_when_file = out;  // killed once a few chunks are on disk, wherever the next one stands
  spec.signal_when_file_bytes = 3 << 20;
  spec.signal_after_ms = 1;
  spec.signal = SIGKILL;
  spec.timeout_s = 600;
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
  // robotd replays it up to its last complete chunk, and says so.
  const auto replay = run_args({ROBOTD_BIN, "--replay", out, "--quiet"});
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.err.find("cut off: up to its last complete chunk"), std::string::npos) << replay.err;
}

TEST(RobotTool, InfoOnGarbageOrMissingFilesExitsTwo) {
  const std::string dir = robot::test::make_temp_dir("garbage");
  robot::test::write_file(dir + "/x.mcap", "this is not an mcap file at all, just text");
  const auto g = run_args({ROBOT_BIN, "info", dir + "/x.mcap"});
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("not an MCAP file"), std::string::npos) << g.err;
  EXPECT_EQ(run_args({ROBOT_BIN, "info", dir + "/missing.mcap"}).exit_code, 2);
}

TEST(RobotTool, RecordThenReplayMeasuresOdometryDeterministically) {
  const std::string dir = robot::test::make_temp_dir("replay");
  const std::string mcap = dir + "/sq.mcap";
  // robotd records its own run; robot replays it.
  const auto rec = run_args({ROBOTD_BIN, "--sim", "square", "--duration", "12", "--record", mcap, "--quiet"});
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  const auto info = JsonParser::parse(last_line(run_args({ROBOT_BIN, "info", mcap, "--json"}).out));
  EXPECT_FALSE(info["truncated"].b);
  bool saw_wheels = false, saw_truth = false;
  for (const auto& c : info["channels"].arr) {
    saw_wheels |= c["topic"].str == "/wheels/joint_states" && c["messages"].num > 1000;
    saw_truth |= c["topic"].str == "/ground_truth/odom";
  }
  EXPECT_TRUE(saw_wheels);
  EXPECT_TRUE(saw_truth);
  const auto a = run_args({ROBOT_BIN, "replay", mcap, "--json"});
  const auto b = run_args({ROBOT_BIN, "replay", mcap, "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);  // deterministic
  const auto j = JsonParser::parse(last_line(a.out));
  EXPECT_EQ(j["wheel_readings_used"].num, j["wheel_samples"].num);
  ASSERT_EQ(j["odometry_final_error_m"].type, robot::test::Json::Type::Number);
  // Wheel odometry over 6 m of a base with systematic errors (hal_sim default): 0.124 m measured.
  EXPECT_LT(j["odometry_final_error_m"].num, 0.2);
  EXPECT_GT(j["odometry_distance_m"].num, 3.0);
  const auto d = run_args({ROBOTD_BIN, "--replay", mcap, "--report", dir + "/r"});
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(robot::test::read_file(dir + "/r/report.json").find("odometry_final_error_m"), std::string::npos);
}

TEST(RobotTool, ReplayOfAFileWithoutWheelsExitsTwo) {
  const std::string dir = robot::test::make_temp_dir("nowheels");
  robot::test::write_file(dir + "/x.mcap", "garbage");
  EXPECT_EQ(run_args({ROBOT_BIN, "replay", dir + "/x.mcap"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOTD_BIN, "--replay", dir + "/x.mcap"}).exit_code, 2);
}

TEST(RobotTool, SameSeedSameRecordingOtherSeedOtherRecording) {
  const std::string dir = robot::test::make_temp_dir("det");
  for (const char* seed : {"3", "3", "4"}) {
    const std::string out = dir + "/" + seed + (robot::test::read_file(dir + "/3.mcap").empty() ? "" : "b") + ".mcap";
    ASSERT_EQ(run_args({ROBOT_BIN, "sim", "corridor", "--seconds", "2", "--seed", seed, "--out", out}).exit_code, 0);
  }
  const std::string a = robot::test::read_file(dir + "/3.mcap"), b = robot::test::read_file(dir + "/3b.mcap");
  const std::string c = robot::test::read_file(dir + "/4b.mcap");
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

// The figures themselves depend on the machine (not asserted); what is checked is that every
// phase ran the loops and the bare loop side by side for the whole time and reported both.
TEST(RobotTool, RtCheckRunsTheLoopsBesideTheBareLoopQuietAndLoaded) {
  const auto p = run_args({ROBOT_BIN, "rt-check", "--seconds", "1", "--json"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto j = JsonParser::parse(last_line(p.out));
  ASSERT_EQ(j["phases"].arr.size(), 2u);
  EXPECT_EQ(j["phases"].arr[0]["load"].str, "quiet");
  EXPECT_EQ(j["phases"].arr[0]["busy_threads"].num, 0);
  EXPECT_EQ(j["phases"].arr[1]["load"].str, "busy");
  EXPECT_EQ(j["phases"].arr[1]["busy_threads"].num, j["cpus"].num);
  for (const auto& phase : j["phases"].arr) {
    for (const char* loop : {"control", "base_io", "bare"}) {
      const double cycles = phase[loop]["cycles"].num + phase[loop]["skipped_periods"].num;
      EXPECT_GE(cycles, 98) << loop;  // 1 s at 100 Hz
      // A machine loaded by other work stretches the phase's end by a few periods (105 seen while
      // a second test suite ran); a double count would be twice as many.
      EXPECT_LE(cycles, 108) << loop;
      EXPECT_GE(phase[loop]["late_max_us"].num, phase[loop]["late_p99_us"].num - 1) << loop;
    }
    EXPECT_GT(phase["p99_ratio"].num, 0);
  }
  EXPECT_EQ(j["control_priority"].num, 80);
}

TEST(RobotTool, RtCheckRefusesBadArgumentsAndHardwareRobots) {
  EXPECT_EQ(run_args({ROBOT_BIN, "rt-check", "--seconds", "0"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOT_BIN, "rt-check", "--load", "heavy"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOT_BIN, "rt-check", "atlantis"}).exit_code, 2);
  std::string cfg = robot::test::read_file(std::string(ROBOT_SOURCE_DIR) + "/app/config/hil.yaml");
  const std::string hil = "  enabled: true ";
  cfg.replace(cfg.find(hil), hil.size(), "  enabled: false");
  const std::string path = robot::test::make_temp_dir("rtcheck") + "/robot.yaml";
  robot::test::write_file(path, cfg);
  const auto p = run_args({ROBOT_BIN, "rt-check", "--config", path});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("drives real hardware"), std::string::npos) << p.err;
}
