// robotd --sim end to end: the mission, the report, determinism, the e-stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/support/allocation_counting.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::Json;
using robot::test::JsonParser;
using robot::test::read_file;
using robot::test::run_args;
using robot::test::run_process;

namespace {
struct SimRun {
  robot::test::ProcessResult proc;
  std::string report_text;
  Json report;
};

SimRun run_sim(std::vector<std::string> extra) {
  const std::string dir = robot::test::make_temp_dir("sim");
  std::vector<std::string> argv = {ROBOTD_BIN, "--sim"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.insert(argv.end(), {"--report", dir, "--quiet"});
  SimRun r;
  r.proc = robot::test::run_args(argv);
  r.report_text = read_file(dir + "/report.json");
  if (!r.report_text.empty()) r.report = JsonParser::parse(r.report_text);
  return r;
}
}  // namespace

// The Foundation targets on the sensor-less square mission (fast in sanitizer builds too); the
// default patrol scenario, with every sensor rendering, has its own test below.
TEST(RobotdSim, SixtySecondMissionMeetsTheFoundationTargets) {
  const SimRun r = run_sim({"square", "--duration", "60"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  const Json& j = r.report;
  EXPECT_EQ(j["mode"].str, "lockstep");
  EXPECT_DOUBLE_EQ(j["sim_time_s"].num, 60.0);
  EXPECT_GT(j["distance_travelled_m"].num, 5.0);
  EXPECT_TRUE(j.at("mission.complete").b);
  EXPECT_LT(j["final_goal_error_m"].num, 0.10);
  EXPECT_NEAR(j.at("control_loop.rate_hz").num, 100.0, 0.01);
  EXPECT_EQ(j.at("control_loop.late_p99_us").num, 0.0);  // lockstep: zero by definition
  ROBOT_CHECK_ALLOCATION_COUNTING(j.at("allocation_counting.active").b, j.at("allocation_counting.counts_malloc").b);
  EXPECT_EQ(j.at("control_loop.allocations_after_warmup").num, 0.0);
  EXPECT_EQ(j.at("base_io_loop.allocations_after_warmup").num, 0.0);
  EXPECT_EQ(j.at("sim_physics_loop.allocations_after_warmup").num, 0.0);
  const double rss10 = j["rss_mb_after_10s"].num, rss_end = j["rss_mb_at_end"].num;
  EXPECT_GT(rss10, 0.0);
  EXPECT_LE(std::abs(rss_end - rss10), 0.01 * rss10);
  EXPECT_TRUE(j["zero_command_sent_at_stop"].b);
  EXPECT_EQ(j.at("safety.estops").num, 0.0);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// Sanitizer runtimes map shadow memory at randomised places, so resident memory varies between
// runs there; everything the robot computed must still be identical.
static std::string without_rss(const std::string& report) {
  std::string out;
  std::size_t pos = 0;
  while (pos < report.size()) {
    const std::size_t nl = report.find('\n', pos);
    const std::string line = report.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos + 1);
    if (line.find("\"rss_mb_") == std::string::npos) out += line;
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return out;
}
#else
static std::string without_rss(const std::string& report) { return report; }
#endif

TEST(RobotdSim, SameSeedGivesByteIdenticalReports) {
  const SimRun a = run_sim({"square", "--duration", "20", "--seed", "7"});
  const SimRun b = run_sim({"square", "--duration", "20", "--seed", "7"});
  ASSERT_EQ(a.proc.exit_code, 0) << a.proc.err;
  ASSERT_FALSE(a.report_text.empty());
  EXPECT_EQ(without_rss(a.report_text), without_rss(b.report_text));
  const SimRun c = run_sim({"square", "--duration", "20", "--seed", "8"});
  EXPECT_NE(a.report["distance_travelled_m"].num, c.report["distance_travelled_m"].num);
}

TEST(RobotdSim, WithoutDurationStopsWhenTheMissionIsDone) {
  const SimRun r = run_sim({"square"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  EXPECT_TRUE(r.report.at("mission.complete").b);
  EXPECT_LT(r.report["sim_time_s"].num, r.report.at("mission.time_s").num + 2.5);
}

TEST(RobotdSim, EStopStopsTheRobotAndLatches) {
  const SimRun r = run_sim({"estop", "--duration", "20"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  EXPECT_EQ(r.report["scenario"].str, "estop");
  EXPECT_EQ(r.report.at("safety.estops").num, 1.0);
  EXPECT_EQ(r.report.at("safety.state").str, "estop_latched");
  EXPECT_FALSE(r.report.at("mission.complete").b);
  // Pressed at 5 s while driving at up to 0.6 m/s: it went no further than ~3 m, then stayed.
  EXPECT_LT(r.report["distance_travelled_m"].num, 3.3);
}

TEST(RobotdSim, DefaultPatrolRunsEverySensorWithoutAllocating) {
  const SimRun r = run_sim({"--duration", "6"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  EXPECT_EQ(r.report["scenario"].str, "patrol");
  for (const char* s : {"mono_camera", "forward_camera", "stereo", "tof", "imu"}) EXPECT_TRUE(r.report.at("sensors").has(s)) << s;
  EXPECT_EQ(r.report.at("sensors.tof.frames").num, 151.0);  // 25 Hz over 6 s, both ends included
  ROBOT_CHECK_ALLOCATION_COUNTING(r.report.at("allocation_counting.active").b, r.report.at("allocation_counting.counts_malloc").b);
  EXPECT_EQ(r.report.at("control_loop.allocations_after_warmup").num, 0.0);
}

// corridor drives on the simulator's truth (mission.driven_on): the simulated operator steers, in a
// loop of its own that allocates nothing once warm, as any real-time loop body.
TEST(RobotdSim, CorridorIsDrivenOnGroundTruthWithoutAllocating) {
  const SimRun r = run_sim({"corridor", "--duration", "4"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  EXPECT_EQ(r.report.at("mission.steered_by").str, "mission_on_ground_truth");
  EXPECT_GT(r.report.at("truth_driver_loop.cycles").num, 300.0);
  ROBOT_CHECK_ALLOCATION_COUNTING(r.report.at("allocation_counting.active").b, r.report.at("allocation_counting.counts_malloc").b);
  EXPECT_EQ(r.report.at("truth_driver_loop.allocations_after_warmup").num, 0.0);
  EXPECT_EQ(r.report.at("control_loop.allocations_after_warmup").num, 0.0);
  const SimRun square = run_sim({"square", "--duration", "1"});
  EXPECT_EQ(square.report.at("mission.steered_by").str, "waypoints");
  EXPECT_EQ(square.report["truth_driver_loop"].type, Json::Type::Null);
}

TEST(RobotdSim, WritesAPlotNextToTheReport) {
  const std::string dir = robot::test::make_temp_dir("plot");
  const auto p = run_args({ROBOTD_BIN, "--sim", "--duration", "5", "--report", dir, "--quiet"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const std::string png = read_file(dir + "/trajectory.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(RobotdSim, UnknownScenarioIsAConfigError) {
  const auto p = run_args({ROBOTD_BIN, "--sim", "no_such_world", "--duration", "1"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("unknown scenario 'no_such_world'"), std::string::npos) << p.err;
}

// The acceptance drive teaches without --report: the map must still carry the true path the
// repeat run's lateral error is measured against (it was written only when a report was asked for,
// and the repeat then reported lateral_rms_m null).
TEST(RobotdSim, ATeachRunWithoutAReportStillStoresTheTruePathForTheRepeat) {
  const std::string dir = robot::test::make_temp_dir("teach_no_report");
  const auto teach = run_args({ROBOTD_BIN, "--sim", "teach_repeat", "--duration", "8", "--seed", "5", "--teach", dir + "/map", "--quiet"});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  const std::string path = read_file(dir + "/map/true_path.txt");
  EXPECT_GT(std::count(path.begin(), path.end(), '\n'), 20);  // 0.1 m apart over ~4 m
  const SimRun r = run_sim({"teach_repeat_repeat", "--duration", "4", "--seed", "6", "--repeat", dir + "/map"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  ASSERT_EQ(r.report["repeat"]["lateral_rms_m"].type, Json::Type::Number) << r.report_text;
  EXPECT_LT(r.report["repeat"]["lateral_rms_m"].num, 1.0);
}

// A box left on a taught route: the repeat steers by the forward camera, the scene reconstruction
// on the mono camera stops the robot short of the box. Without the obstacle stop the same run
// drives into it (box 9 at 13.8 s, seed 6).
TEST(RobotdSim, TheRepeatRunStopsShortOfABoxLeftOnTheTaughtRoute) {
  const std::string dir = robot::test::make_temp_dir("repeat_blocked");
  const auto teach = run_args({ROBOTD_BIN, "--sim", "teach_repeat", "--duration", "20", "--seed", "5", "--teach", dir + "/map", "--quiet"});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  const SimRun r = run_sim({"teach_repeat_repeat_blocked", "--duration", "30", "--seed", "6", "--repeat", dir + "/map"});
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  EXPECT_EQ(r.report["collisions"].num, 0) << r.report_text;
  const Json& stop = r.report["obstacle_stop"];
  EXPECT_EQ(stop["fed_by"].str, "scene_reconstruction");
  EXPECT_GE(stop["stops"].num, 1);
  EXPECT_GE(stop["true_min_clearance_m"].num, 0.3);
  EXPECT_EQ(stop["last_halt_facing"].str, "box 9");  // the added box, after the route's nine buildings
  EXPECT_GE(stop["true_gap_ahead_at_last_halt_m"].num, 0.3);
  // Waiting for the box is not an intervention: the robot stays localised in front of it.
  EXPECT_EQ(r.report["repeat"]["interventions"].num, 0);
  EXPECT_GE(r.report["repeat"]["localised_frames"].num, 0.95 * r.report["repeat"]["frames"].num);
}

// A teach run whose map cannot be written is refused before it drives, not found out at the end
// with the taught route lost (it drove the whole route and exited 0).
TEST(RobotdSim, ATeachDirectoryThatCannotBeWrittenIsRefusedBeforeTheRobotDrives) {
  const std::string dir = robot::test::make_temp_dir("teach_unwritable");
  robot::test::write_file(dir + "/a_file", "x");
  const auto r = run_args({ROBOTD_BIN, "--sim", "teach_repeat", "--duration", "5", "--seed", "5", "--teach", dir + "/a_file", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--teach: cannot create the map directory"), std::string::npos) << r.err;
}

// The scene reconstruction corrects the wheel odometry's heading from the images: on seed 1's base
// (its wheels drift the odometry's yaw by most of a degree a second) the correction it reports
// matches the odometry's true heading error at the end; on seed 2's, whose odometry holds its
// heading, it stays small.
TEST(RobotdSim, TheSceneReconstructionMeasuresTheOdometrysHeadingDrift) {
  const SimRun drifting = run_sim({"corridor_blocked_autonomous", "--seed", "1", "--duration", "20"});
  ASSERT_EQ(drifting.proc.exit_code, 0) << drifting.proc.err;
  const double truth = drifting.report["odometry_final_heading_error_deg"].num;
  const double seen = drifting.report["scene_reconstruction"]["odometry_heading_correction_deg"].num;
  std::printf("seed 1: odometry heading error %.2f deg, the images' correction %.2f deg\n", truth, seen);
  EXPECT_GT(std::abs(truth), 5.0);
  EXPECT_LT(std::abs(seen + truth), 0.25 * std::abs(truth));
  const SimRun holding = run_sim({"corridor_blocked", "--seed", "2", "--duration", "20"});
  ASSERT_EQ(holding.proc.exit_code, 0) << holding.proc.err;
  const double truth2 = holding.report["odometry_final_heading_error_deg"].num;
  const double seen2 = holding.report["scene_reconstruction"]["odometry_heading_correction_deg"].num;
  std::printf("seed 2: odometry heading error %.2f deg, the images' correction %.2f deg\n", truth2, seen2);
  EXPECT_LT(std::abs(seen2 + truth2), 1.0);
}
