// Replay as a device provider: a recorded simulated run goes back through robotd's own loops and
// pipelines, and the pipelines' outputs come out bit for bit as they did live.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::run_args;

namespace {
// The text of report.json's object under `key` (the writer's number formatting is exact, so equal
// text is equal numbers).
std::string section(const std::string& report, const std::string& key) {
  const std::size_t at = report.find("\"" + key + "\": {");
  if (at == std::string::npos) return {};
  const std::size_t end = report.find('}', at);
  return report.substr(at, end - at + 1);
}

// Runs `robotd --sim ARGS --record DIR/run.mcap --report DIR/live`, then replays the recording
// (with `replay_args`) into DIR/rep; returns the two report.json texts (empty on a failed run).
struct LiveAndReplay {
  std::string dir, live, replay;
};
LiveAndReplay record_and_replay(const char* name, std::vector<std::string> sim_args, std::vector<std::string> replay_args = {}) {
  LiveAndReplay r{robot::test::make_temp_dir(name), {}, {}};
  std::vector<std::string> live = {ROBOTD_BIN, "--sim"};
  live.insert(live.end(), sim_args.begin(), sim_args.end());
  for (const std::string& a : {std::string("--record"), r.dir + "/run.mcap", std::string("--report"), r.dir + "/live", std::string("--quiet")})
    live.push_back(a);
  const auto l = run_args(live);
  EXPECT_EQ(l.exit_code, 0) << l.err;
  std::vector<std::string> rep = {ROBOTD_BIN, "--replay", r.dir + "/run.mcap", "--report", r.dir + "/rep", "--quiet"};
  rep.insert(rep.end(), replay_args.begin(), replay_args.end());
  const auto p = run_args(rep);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  if (l.exit_code == 0 && p.exit_code == 0) {
    r.live = robot::test::read_file(r.dir + "/live/report.json");
    r.replay = robot::test::read_file(r.dir + "/rep/report.json");
  }
  return r;
}
}  // namespace

TEST(RobotdReplay, TheToFOdometryOfAReplayedRunEqualsTheLiveOneBitForBit) {
  const std::string dir = robot::test::make_temp_dir("replay");
  const auto live = run_args({ROBOTD_BIN, "--sim", "tof_square", "--duration", "12", "--seed", "3", "--record", dir + "/a.mcap",
                              "--report", dir + "/live", "--quiet"});
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const auto rep = run_args({ROBOTD_BIN, "--replay", dir + "/a.mcap", "--report", dir + "/rep", "--quiet"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const std::string a = robot::test::read_file(dir + "/live/report.json");
  const std::string b = robot::test::read_file(dir + "/rep/report.json");
  const std::string tof_live = section(a, "tof_odometry");
  ASSERT_NE(tof_live.find("\"registrations\""), std::string::npos) << a;
  EXPECT_EQ(tof_live, section(b, "tof_odometry"));
  const auto j = robot::test::JsonParser::parse(b);
  EXPECT_EQ(j["replay"].str, dir + "/a.mcap");
  EXPECT_TRUE(j["ground_truth"].b);
  // The pipeline's loops ran through the whole recording, not only its ToF section.
  const auto k = robot::test::JsonParser::parse(a);
  EXPECT_EQ(j["tof_pipeline_loop"]["cycles"].num, k["tof_pipeline_loop"]["cycles"].num);
  EXPECT_EQ(j["odometry_fusion_loop"]["cycles"].num, k["odometry_fusion_loop"]["cycles"].num);
}

TEST(RobotdReplay, RobotDiffFindsNoDifferenceInTheReplayedOutputAndTheDifferenceOfAnotherSeed) {
  const std::string dir = robot::test::make_temp_dir("rdiff");
  for (const char* seed : {"3", "4"}) {
    const auto live = run_args({ROBOTD_BIN, "--sim", "tof_square", "--duration", "8", "--seed", seed, "--record",
                                dir + "/live" + seed + ".mcap", "--quiet"});
    ASSERT_EQ(live.exit_code, 0) << live.err;
  }
  const auto rep = run_args({ROBOTD_BIN, "--replay", dir + "/live3.mcap", "--record", dir + "/rep3.mcap", "--quiet"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const auto same = run_args({ROBOT_BIN, "diff", dir + "/live3.mcap", dir + "/rep3.mcap", "--channel", "/tof_odometry/odom", "--json"});
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  const auto js = robot::test::JsonParser::parse(robot::test::last_line(same.out));
  ASSERT_EQ(js["channels"].arr.size(), 1u);
  EXPECT_GT(js["channels"].arr[0]["messages_a"].num, 700);  // 8 s at 100 Hz
  EXPECT_EQ(js["channels"].arr[0]["differing_messages"].num, 0);
  // Another seed is another drive: robot diff says where it starts to differ and by how much.
  const auto other = run_args({ROBOT_BIN, "diff", dir + "/live3.mcap", dir + "/live4.mcap", "--channel", "/tof_odometry/odom", "--json",
                               "--plot", dir + "/d.png"});
  EXPECT_EQ(other.exit_code, 1) << other.err;
  const auto jo = robot::test::JsonParser::parse(robot::test::last_line(other.out));
  EXPECT_GT(jo["channels"].arr[0]["max_position_difference_m"].num, 0.0);
  EXPECT_GE(jo["channels"].arr[0]["first_difference_index"].num, 0);
  EXPECT_EQ(robot::test::read_file(dir + "/d.png").substr(1, 3), "PNG");
  EXPECT_EQ(run_args({ROBOT_BIN, "diff", dir + "/live3.mcap"}).exit_code, 2);
  EXPECT_EQ(run_args({ROBOT_BIN, "diff", dir + "/live3.mcap", dir + "/missing.mcap"}).exit_code, 2);
}

TEST(RobotdReplay, TheSceneReconstructionOfARecordedMonoCameraEqualsTheLiveOne) {
  // Live, the pipeline is the camera's only reader and hands the recorder a copy of every frame.
  const std::string dir = robot::test::make_temp_dir("replay_mono");
  const auto live = run_args({ROBOTD_BIN, "--sim", "corridor_blocked", "--duration", "6", "--seed", "2", "--record",
                              dir + "/c.mcap", "--report", dir + "/live", "--quiet"});
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const auto rep = run_args({ROBOTD_BIN, "--replay", dir + "/c.mcap", "--report", dir + "/rep", "--quiet"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const auto a = robot::test::JsonParser::parse(robot::test::read_file(dir + "/live/report.json"));
  const auto b = robot::test::JsonParser::parse(robot::test::read_file(dir + "/rep/report.json"));
  const auto& sa = a["scene_reconstruction"];
  const auto& sb = b["scene_reconstruction"];
  EXPECT_EQ(sa["frames"].num, 90);  // 15 Hz for 6 s: the recorder took none from the pipeline
  EXPECT_GT(sa["map_points"].num, 50);
  EXPECT_EQ(sb["frames"].num, sa["frames"].num);
  EXPECT_EQ(sb["map_points"].num, sa["map_points"].num);
  EXPECT_EQ(sb["mean_tracked_per_frame"].num, sa["mean_tracked_per_frame"].num);
  EXPECT_EQ(sb["unhealthy_frames"].num, sa["unhealthy_frames"].num);
  const auto info = run_args({ROBOT_BIN, "info", dir + "/c.mcap"});
  const std::size_t line = info.out.find("/camera/mono/image ");
  ASSERT_NE(line, std::string::npos) << info.out;
  const std::string row = info.out.substr(line, info.out.find('\n', line) - line);
  EXPECT_NE(row.find(" 90 msgs"), std::string::npos) << row;
}

TEST(RobotdReplay, PersonFollowingOnARecordedStereoHeadEqualsTheLiveRun) {
  // Live, the pipeline reads the stereo head and steers; replayed, the base is the recording's
  // and the pipeline sees the same pairs at the same times.
  const LiveAndReplay r = record_and_replay("replay_follow", {"follow", "--duration", "8", "--seed", "4"});
  ASSERT_FALSE(r.live.empty());
  const std::string& a = r.live;
  const std::string& b = r.replay;
  const auto ja = robot::test::JsonParser::parse(a);
  EXPECT_GT(ja["follow"]["frames"].num, 90);  // 12.5 Hz for 8 s
  EXPECT_GT(ja["follow"]["healthy_frames"].num, 60);
  EXPECT_EQ(section(a, "follow"), section(b, "follow"));
}

TEST(RobotdReplay, TheSafetyInputsComeBackSoAReplayedEStopLatchesAsItDidLive) {
  // estop: the e-stop pressed for a second at 5 s; the supervisor latches the stop.
  const LiveAndReplay r = record_and_replay("replay_estop", {"estop", "--duration", "9", "--seed", "2"});
  ASSERT_FALSE(r.live.empty());
  const auto live = robot::test::JsonParser::parse(r.live);
  const auto rep = robot::test::JsonParser::parse(r.replay);
  ASSERT_EQ(live["safety"]["estops"].num, 1) << r.live;
  EXPECT_EQ(section(r.live, "safety"), section(r.replay, "safety"));
  EXPECT_EQ(rep["safety"]["estops"].num, 1);
  EXPECT_EQ(rep["safety"]["state"].str, live["safety"]["state"].str);
}

namespace {
// map.yaml with each true_pose (the simulator's ground truth, not an estimate) written as
// "<truth>", its numbers appended to `poses` (compared within a tolerance by the caller).
std::string without_true_poses(const std::string& yaml, std::vector<double>& poses) {
  std::istringstream in(yaml);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::size_t at = line.find("true_pose: [");
    if (at != std::string::npos) {
      std::istringstream nums(line.substr(at + 12));
      double v;
      char sep;
      while (nums >> v) {
        poses.push_back(v);
        nums >> sep;
      }
      line = line.substr(0, at) + "true_pose: <truth>";
    }
    out += line + "\n";
  }
  return out;
}
}  // namespace

TEST(RobotdReplay, TeachingAgainFromARecordedTeachDriveGivesTheSameMap) {
  const std::string dir = robot::test::make_temp_dir("replay_teach");
  const auto live = run_args({ROBOTD_BIN, "--sim", "teach_repeat", "--duration", "10", "--seed", "5", "--teach", dir + "/map", "--record",
                              dir + "/t.mcap", "--report", dir + "/live", "--quiet"});
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const auto rep = run_args({ROBOTD_BIN, "--replay", dir + "/t.mcap", "--teach", dir + "/map2", "--report", dir + "/rep", "--quiet"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const auto a = robot::test::JsonParser::parse(robot::test::read_file(dir + "/live/report.json"));
  const auto b = robot::test::JsonParser::parse(robot::test::read_file(dir + "/rep/report.json"));
  EXPECT_EQ(a["teach"]["frames"].num, 150);
  EXPECT_GT(a["teach"]["key_images"].num, 3);
  for (const char* k : {"frames", "key_images", "segment_points", "failed_segments", "mean_tracked_points", "map_bytes", "path_length_m"})
    EXPECT_EQ(a["teach"][k].num, b["teach"][k].num) << k;
  // The estimator's map is the same to the bit; the true poses stored beside it come back from the
  // recorded quaternions, so their yaw may differ in the last digit.
  std::vector<double> pa, pb;
  const std::string ya = without_true_poses(robot::test::read_file(dir + "/map/map.yaml"), pa);
  const std::string yb = without_true_poses(robot::test::read_file(dir + "/map2/map.yaml"), pb);
  EXPECT_EQ(ya, yb);
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_FALSE(pa.empty());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_NEAR(pa[i], pb[i], 1e-12) << i;
  for (int k = 0; k < a["teach"]["key_images"].num; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/key_%04d.png", k);
    EXPECT_EQ(robot::test::read_file(dir + "/map" + name), robot::test::read_file(dir + "/map2" + name)) << name;
  }
}

TEST(RobotdReplay, ArmTrackingOnARecordedMonoCameraEqualsTheLiveRun) {
  const LiveAndReplay r = record_and_replay("replay_arm", {"arm_tracking", "--duration", "4", "--seed", "8"});
  ASSERT_FALSE(r.live.empty());
  const std::string& a = r.live;
  const std::string& b = r.replay;
  EXPECT_EQ(robot::test::JsonParser::parse(a)["arm_tracking"]["frames"].num, 60);
  // The section holds arrays (joint angles and their sigmas): compare up to the section's end.
  const auto cut = [](const std::string& report) {
    const std::size_t at = report.find("\"arm_tracking\": {");
    return at == std::string::npos ? std::string() : report.substr(at, report.find("\n  }", at) - at);
  };
  ASSERT_FALSE(cut(a).empty());
  EXPECT_EQ(cut(a), cut(b));
}

TEST(RobotdReplay, OnTheWallClockARecordingReplaysAtRecordedSpeedThroughThePipelines) {
  // Real threads, the recording's time base: not bit for bit (frames meet the loops at wall-clock
  // instants), but every recorded frame reaches the pipeline and the run lasts as long as the recording.
  const LiveAndReplay r = record_and_replay("replay_rt", {"tof_square", "--duration", "6", "--seed", "3"}, {"--realtime"});
  ASSERT_FALSE(r.live.empty());
  const auto a = robot::test::JsonParser::parse(r.live);
  const auto b = robot::test::JsonParser::parse(r.replay);
  EXPECT_EQ(b["mode"].str, "realtime");
  EXPECT_GE(b["sim_time_s"].num, 5.9);  // the wall-clock length of the run: the recording's, not a burst
  EXPECT_GE(b["tof_odometry"]["frames"].num, a["tof_odometry"]["frames"].num - 2);
  EXPECT_GE(b["tof_odometry"]["registrations"].num, a["tof_odometry"]["registrations"].num - 2);
  EXPECT_NEAR(b["distance_travelled_m"].num, a["distance_travelled_m"].num, 0.02);
  EXPECT_LT(b["tof_odometry"]["fused_final_error_m"].num, 0.05);
}
