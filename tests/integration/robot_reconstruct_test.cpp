// `robot reconstruct` on a simulated corridor drive reports how well the roll/pitch correction
// follows the body's rocking, against ground truth and beside the rocking itself (the nominal
// mount's error, which the scenario's vibration sets), and the tracking error beside KLT's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::run_args;

TEST(RobotReconstruct, TheAttitudeCorrectionIsMeasuredAgainstTheRockingItFollows) {
  const std::string dir = robot::test::make_temp_dir("reconstruct");
  ASSERT_EQ(run_args({ROBOT_BIN, "sim", "corridor", "--seconds", "10", "--seed", "3", "--out", dir + "/c.mcap"}).exit_code, 0);
  const auto p = run_args({ROBOT_BIN, "reconstruct", dir + "/c.mcap", "--json"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto j = robot::test::JsonParser::parse(p.out.substr(p.out.rfind('\n', p.out.size() - 2) + 1));
  const auto& a = j["attitude_rms_error_deg"];
  // The corridor rocks the body by about a degree (vibration and pitching under acceleration).
  EXPECT_GT(a["uncorrected_roll"].num, 0.3);
  EXPECT_LT(a["uncorrected_roll"].num, 1.0);
  EXPECT_GT(a["uncorrected_pitch"].num, 0.3);
  EXPECT_LT(a["uncorrected_pitch"].num, 1.0);
  // The correction follows the rocking (measured here: 0.43 against 0.57 degrees of roll, 0.30
  // against 0.55 of pitch; the first second is the robot accelerating from rest, and roll shares
  // the image's motion with the heading's correction).
  EXPECT_LT(a["roll"].num, 0.9 * a["uncorrected_roll"].num);
  EXPECT_LT(a["pitch"].num, 0.8 * a["uncorrected_pitch"].num);
  EXPECT_GT(j["frames"].num, 140);
  // The guided matcher's refined tracks against OpenCV's pyramidal Lucas-Kanade on the same
  // features (0.21 against 0.38 px here): without dropping the matches whose refinement fails they
  // were level (0.45 against 0.44 px on 40 s of seed 2).
  EXPECT_GT(j["tracking_pairs"].num, 5000);
  EXPECT_LT(j["tracking_error_px"].num, 0.8 * j["klt_tracking_error_px"].num);
}

// The world a recording is scored against is the one it names (/robotd/run_info): a corridor_blocked
// recording scored against the corridor counted its box on the path as phantom cells. Another world
// given with --scenario is used, and the mismatch said.
TEST(RobotReconstruct, TheRecordingsOwnScenarioIsTheDefaultWorld) {
  const std::string dir = robot::test::make_temp_dir("reconstruct");
  ASSERT_EQ(run_args({ROBOTD_BIN, "--sim", "corridor_blocked", "--duration", "3", "--seed", "2", "--record", dir + "/b.mcap", "--quiet"})
                .exit_code,
            0);
  const auto own = run_args({ROBOT_BIN, "reconstruct", dir + "/b.mcap", "--json"});
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_EQ(own.err.find("recorded in scenario"), std::string::npos) << own.err;
  const auto other = run_args({ROBOT_BIN, "reconstruct", dir + "/b.mcap", "--scenario", "corridor", "--json"});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(other.err.find("recorded in scenario 'corridor_blocked'; scoring against 'corridor'"), std::string::npos) << other.err;
}
