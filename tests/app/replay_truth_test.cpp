// The recorded ground truth comes back whole on replay: pose and twist (the status file's true speed
// and a replay's own recording of /ground_truth/odom are built from them).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "app/recording/ros_messages.hpp"
#include "app/replay/replay_log.hpp"
#include "tests/support/run_process.hpp"
#include "tests/support/test_recording.hpp"

namespace rec = robot::recording;

TEST(ReplayLog, TheGroundTruthKeepsItsRecordedTwist) {
  const std::string path = robot::test::make_temp_dir("replaytruth") + "/truth.mcap";
  robot::test::TestRecording r;
  ASSERT_EQ(r.open(path), "");
  const std::uint16_t wheels = r.channel(rec::kJointStateSchema, "/wheels/joint_states");
  const std::uint16_t truth = r.channel(rec::kOdometrySchema, "/ground_truth/odom");
  for (int i = 1; i <= 20; ++i) {
    const std::int64_t t = i * 10'000'000LL;
    r.put_wheels(wheels, t, 0.01 * i, 1.0);
    const double lin[3] = {0.25 + 0.01 * i, 0, 0}, ang[3] = {0, 0, -0.5};
    const double zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    rec::encode_odometry(r.buf(), t, "world", "base_link", rec::planar_pose(0.003 * i, 0, 0.1), lin, ang, zero);
    r.put(truth, t);
  }
  ASSERT_EQ(r.close(), "");
  robot::app::ReplayLog log;
  ASSERT_EQ(robot::app::load_replay_log(path, log), "");
  ASSERT_EQ(log.truth.size(), 20u);
  EXPECT_DOUBLE_EQ(log.truth[4].linear_mps, 0.30);
  EXPECT_DOUBLE_EQ(log.truth[4].angular_radps, -0.5);
  EXPECT_NEAR(log.truth[4].yaw_rad, 0.1, 1e-12);
  EXPECT_NEAR(log.truth[4].x_m, 0.015, 1e-12);
}
