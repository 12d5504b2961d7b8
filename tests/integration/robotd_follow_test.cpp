// robotd --sim person following end to end, on the simulator's ground truth: the second person
// crosses between the robot and the followed person inside the camera's view and does not capture
// the track, nor does a look-alike in the same shirt (follow; the crossing's geometry is checked on
// the ground truth so that wrong_target_s = 0 cannot pass vacuously), a person crossing the
// robot's way from outside the camera's view waits for it rather than walk into it (without
// yielding they do), the person who stops for 5 s and turns round keeps the track
// (follow_stop_turn), and a person standing in the robot's path is not run into (follow_blocked)
// -- the stereo corridor ranger feeds the safety supervisor's obstacle stop; the same run with the
// obstacle stop switched off in the robot file touches them, so the stop is what keeps them apart.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::Json;
using robot::test::JsonParser;
using robot::test::read_file;

namespace {

struct FollowRun {
  robot::test::ProcessResult proc;
  Json report;
  bool ok = false;
};

FollowRun run_follow(const std::string& scenario, const std::string& seconds, const std::string& seed, std::vector<std::string> env = {}) {
  const std::string dir = robot::test::make_temp_dir("follow");
  robot::test::RunSpec spec;
  spec.argv = {ROBOTD_BIN, "--sim", scenario, "--duration", seconds, "--seed", seed, "--report", dir, "--quiet"};
  spec.env = std::move(env);
  spec.timeout_s = 280;
  FollowRun r;
  r.proc = robot::test::run_process(spec);
  const std::string text = read_file(dir + "/report.json");
  if (!text.empty()) {
    r.report = JsonParser::parse(text);
    r.ok = true;
  }
  return r;
}

// A data directory whose robot file is sim.yaml with the obstacle stop switched off (the
// scenarios still come from the source tree).
std::string robot_without_obstacle_stop() {
  const std::string dir = robot::test::make_temp_dir("no_obstacle_stop");
  ::mkdir((dir + "/config").c_str(), 0755);
  std::ifstream in(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  robot::test::write_file(dir + "/config/sim.yaml", ss.str() + "\nobstacle_stop:\n  enabled: false\n");
  return dir;
}

// A data directory whose `follow` scenario is the shipped one with the second person's entry
// replaced: `replace` swaps one line of it for the text given (the robot file still comes from the
// source tree). Empty: the line is not in follow.yaml any more.
std::string follow_variant(const std::string& tag, const std::string& line, const std::string& replacement) {
  const std::string dir = robot::test::make_temp_dir(tag);
  ::mkdir((dir + "/scenarios").c_str(), 0755);
  std::ifstream in(std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/follow.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::size_t at = text.find(line);
  if (at == std::string::npos) return {};
  text.replace(at, line.size(), replacement);
  robot::test::write_file(dir + "/scenarios/follow.yaml", text);
  return dir;
}

// The second person's path in follow.yaml: they cross between the robot and the followed person
// while the latter stands at (8.5, 1.5) (9.6-12.6 s).
const std::string kCrossingPath = "      path_m: [[10.33, -3.73], [5.2, 6.5]]\n";
// The path they had before: across the robot's way at x = 6.5 from its front right, about 70 deg
// off the camera's axis (outside its view), reaching the robot's line at about 8-9 s.
const std::string kSideEntryPath = "      path_m: [[6.5, -3.0], [6.5, 6.0]]\n";

}  // namespace

TEST(RobotdFollow, TheSecondPersonCrossesInViewWithoutCapturingTheTrack) {
  // The crossing is at 10.5-12.5 s; 20 s covers it and the walk on. The geometry first (ground
  // truth alone): the crosser was inside the camera's view and nearer than the followed person, and
  // covered them in bearing -- without that, wrong_target_s = 0 would show nothing.
  const FollowRun r = run_follow("follow", "20", "4");
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  ASSERT_TRUE(r.ok);
  const Json& f = r.report["follow"];
  // The same crossing by a look-alike: the crosser wears the followed person's shirt, so the
  // appearance histogram cannot tell them apart and the stereo identity checks have to.
  const std::string twin_dir = follow_variant("follow_twin", "    - texture: shirt_b\n", "    - texture: shirt_a\n");
  ASSERT_FALSE(twin_dir.empty()) << "follow.yaml's second person no longer wears shirt_b";
  const FollowRun twin = run_follow("follow", "20", "4", {"ROBOTD_DATA_DIR=" + twin_dir});
  ASSERT_EQ(twin.proc.exit_code, 0) << twin.proc.err;
  ASSERT_TRUE(twin.ok);
  const Json& g = twin.report["follow"];
  for (const auto& [name, rep] : {std::pair<const char*, const Json*>{"shirt_b", &f}, {"look-alike", &g}})
    std::printf("[ figures  ] crossing in view, seed 4, %s: in view %.2f s, covering %.2f s, min separation %.2f deg; wrong target %.2f s, "
                "occluded %g frames, rejected %g, lost %.2f s, track error %.3f m\n",
                name, (*rep)["crossing_in_view_s"].num, (*rep)["crossing_occluding_s"].num, (*rep)["crossing_min_separation_deg"].num,
                (*rep)["wrong_target_s"].num, (*rep)["occluded_frames"].num, (*rep)["identity_rejected_frames"].num, (*rep)["target_lost_s"].num,
                (*rep)["track_error_m"].num);
  for (const Json* rep : {&f, &g}) {
    EXPECT_GE((*rep)["crossing_in_view_s"].num, 0.6) << "the second person did not cross in the camera's view";
    EXPECT_GE((*rep)["crossing_occluding_s"].num, 0.4) << "the second person did not pass between the robot and the followed one";
    EXPECT_LT((*rep)["crossing_min_separation_deg"].num, 5.0);
    EXPECT_EQ((*rep)["wrong_target_s"].num, 0) << "the crossing person captured the track";
    EXPECT_GE((*rep)["occluded_frames"].num, 2) << "the tracker did not see the crosser in front of its target";
    EXPECT_GE((*rep)["identity_rejected_frames"].num, 1);
    EXPECT_LE((*rep)["target_lost_s"].num, 0.5);
    EXPECT_LT((*rep)["track_error_m"].num, 0.2);
  }
  EXPECT_EQ(r.report["collisions"].num, 0);
  EXPECT_EQ(twin.report["collisions"].num, 0);
}

TEST(RobotdFollow, TheCrossingPersonWaitsForTheRobotInsteadOfWalkingIntoIt) {
  // The second person on the path they had before follow's crossing moved into view: across the
  // robot's way from its front right, outside the camera's view, at about 8-9 s; 20 s covers their
  // wait and the crossing behind the robot.
  const std::string yields_dir = follow_variant("side_entry", kCrossingPath, kSideEntryPath);
  ASSERT_FALSE(yields_dir.empty()) << "follow.yaml no longer has the second person's crossing path";
  const FollowRun yields = run_follow("follow", "20", "4", {"ROBOTD_DATA_DIR=" + yields_dir});
  ASSERT_EQ(yields.proc.exit_code, 0) << yields.proc.err;
  ASSERT_TRUE(yields.ok);
  const std::string no_yield_dir = follow_variant("side_entry_no_yielding", kCrossingPath, kSideEntryPath + "      yields_to_robot: false\n");
  const FollowRun walks_in = run_follow("follow", "20", "4", {"ROBOTD_DATA_DIR=" + no_yield_dir});
  ASSERT_EQ(walks_in.proc.exit_code, 0) << walks_in.proc.err;
  ASSERT_TRUE(walks_in.ok);
  std::printf("[ figures  ] crossing, seed 4: yielding %g contacts (%g waits, %.2f s, min clearance %.3f m); without it %g (%s at %.2f s)\n",
              yields.report["collisions"].num, yields.report.at("collision.pedestrian_waits").num,
              yields.report.at("collision.pedestrian_wait_s").num, yields.report.at("collision.min_clearance_m").num,
              walks_in.report["collisions"].num, walks_in.report.at("collision.first_contact_with").str.c_str(),
              walks_in.report.at("collision.first_contact_s").num);
  EXPECT_EQ(yields.report["collisions"].num, 0);
  // They never come between the robot and the followed person in the camera's view: this geometry
  // tests the yielding, not the tracker.
  EXPECT_EQ(yields.report.at("follow.crossing_in_view_s").num, 0);
  EXPECT_GE(yields.report.at("collision.pedestrian_waits").num, 1);
  EXPECT_EQ(walks_in.report.at("collision.pedestrian_waits").num, 0);
  EXPECT_EQ(walks_in.report["collisions"].num, 1) << "without yielding the crossing person should walk into the robot";
  EXPECT_EQ(walks_in.report.at("collision.first_contact_with").str, "person 1");
}

TEST(RobotdFollow, PersonStoppingAndTurningRoundKeepsTheTrack) {
  // The person stands still from 4.75 s to 9.75 s, turning to the side and round to face the robot,
  // then walks on; 20 s covers the stop and the walk after it.
  const FollowRun r = run_follow("follow_stop_turn", "20", "4");
  ASSERT_EQ(r.proc.exit_code, 0) << r.proc.err;
  ASSERT_TRUE(r.ok);
  const Json& f = r.report["follow"];
  std::printf("[ figures  ] stop and turn, seed 4: lost %.2f s, tracking %.2f s, track error %.3f m, distance rms %.3f m, min %.2f m\n",
              f["target_lost_s"].num, f["tracking_s"].num, f["track_error_m"].num, f["distance_rms_error_m"].num, f["min_distance_m"].num);
  EXPECT_LE(f["target_lost_s"].num, 0.0) << "the track was lost while the person stood or turned";
  EXPECT_GT(f["tracking_s"].num, 17.0);
  EXPECT_LT(f["track_error_m"].num, 0.2);
  EXPECT_GE(f["min_distance_m"].num, 1.0);
  EXPECT_EQ(r.report["collisions"].num, 0);
}

TEST(RobotdFollow, StopsForAPersonStandingInItsPath) {
  // The followed person walks past someone standing still beside the line the robot drives along,
  // reached at about 6 s; 12 s covers it.
  const FollowRun with = run_follow("follow_blocked", "12", "4");
  ASSERT_EQ(with.proc.exit_code, 0) << with.proc.err;
  ASSERT_TRUE(with.ok);
  const FollowRun without = run_follow("follow_blocked", "12", "4", {"ROBOTD_DATA_DIR=" + robot_without_obstacle_stop()});
  ASSERT_EQ(without.proc.exit_code, 0) << without.proc.err;
  ASSERT_TRUE(without.ok);
  std::printf("[ figures  ] person in the way, seed 4: with the obstacle stop %g contacts (min clearance %.3f m, %g stops), "
              "without it %g (first with %s at %.2f s, min clearance %.3f m)\n",
              with.report["collisions"].num, with.report.at("collision.min_clearance_m").num, with.report.at("obstacle_stop.stops").num,
              without.report["collisions"].num, without.report.at("collision.first_contact_with").str.c_str(),
              without.report.at("collision.first_contact_s").num, without.report.at("collision.min_clearance_m").num);
  EXPECT_EQ(with.report.at("obstacle_stop.fed_by").str, "person_following");
  EXPECT_GE(with.report.at("obstacle_stop.stops").num, 1);
  EXPECT_EQ(with.report["collisions"].num, 0);
  EXPECT_GT(with.report.at("collision.min_clearance_m").num, 0.3);
  EXPECT_EQ(without.report["obstacle_stop"].type, Json::Type::Null);
  EXPECT_GE(without.report["collisions"].num, 1) << "the standing person was not in the robot's way: the test shows nothing";
  EXPECT_EQ(without.report.at("collision.first_contact_with").str, "person 1");
}

TEST(RobotdFollow, RecordsTheMotionMaskAndTheFollowStateEveryFrame) {
  const std::string dir = robot::test::make_temp_dir("follow_record");
  const auto run = robot::test::run_args({ROBOTD_BIN, "--sim", "follow", "--duration", "6", "--seed", "4", "--record", dir + "/f.mcap",
                                          "--report", dir, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json report = JsonParser::parse(read_file(dir + "/report.json"));
  const double frames = report.at("follow.frames").num;
  // Filling the mask pool and the obstacle feed costs the loop no allocation.
  EXPECT_EQ(report.at("person_following_loop.allocations_after_warmup").num, 0);
  const auto info = robot::test::run_args({ROBOT_BIN, "info", dir + "/f.mcap", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const std::size_t nl = info.out.find_last_of('\n', info.out.size() >= 2 ? info.out.size() - 2 : 0);
  const Json j = JsonParser::parse(info.out.substr(nl == std::string::npos ? 0 : nl + 1));
  EXPECT_EQ(j["undecodable_messages"].num, 0);
  std::map<std::string, const Json*> ch;
  for (const Json& c : j["channels"].arr) ch[c["topic"].str] = &c;
  ASSERT_TRUE(ch.count("/person_following/motion_mask"));
  ASSERT_TRUE(ch.count("/person_following/state"));
  EXPECT_EQ((*ch["/person_following/motion_mask"])["schema"].str, "sensor_msgs/msg/Image");
  EXPECT_EQ((*ch["/person_following/state"])["schema"].str, "std_msgs/msg/String");
  // One of each per stereo frame (the mask pool may drop one when the recorder falls behind).
  EXPECT_GE((*ch["/person_following/motion_mask"])["messages"].num, frames - 2);
  EXPECT_EQ((*ch["/person_following/state"])["messages"].num, frames);
}
