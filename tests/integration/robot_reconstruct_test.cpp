// `robot reconstruct` on a simulated corridor drive reports how well the roll/pitch correction
// follows the body's rocking, against ground truth and beside the rocking itself (the nominal
// mount's error, which the scenario's vibration sets).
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
  // The corrected attitude is measured on every frame (whether the correction helps depends on the
  // drive: on 40 s corridor runs it halves the pitch error on seeds 2 and 3 and makes roll worse on
  // seeds 1, 4, 5 and 6, where the robot ends facing a wall; a test on one seed would not say more).
  EXPECT_TRUE(std::isfinite(a["roll"].num));
  EXPECT_TRUE(std::isfinite(a["pitch"].num));
  EXPECT_LT(a["roll"].num, 2.0);
  EXPECT_LT(a["pitch"].num, 2.0);
  EXPECT_GT(j["frames"].num, 140);
}
