// A recording stamped on the monotonic clock (a robot's, or a real-time run's: seconds since boot)
// replays from its own first second, not from 0: lockstep does not idle through the boot time, and
// the safety inputs are in force from the start (no e-stop latched for the silence before them).
#include <gtest/gtest.h>

#include <unistd.h>

#include <string>
#include <vector>

#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"
#include "tests/support/test_recording.hpp"

namespace rec = robot::recording;

namespace {
constexpr std::int64_t kBoot = 5'000'300'000'000LL;  // 5000.3 s after boot

std::string write_boot_stamped_recording(const std::string& path) {
  robot::test::TestRecording r;
  std::string err = r.open(path);
  if (!err.empty()) return err;
  const std::uint16_t info = r.channel(rec::kRunInfoSchema, "/robotd/run_info");
  const std::uint16_t wheels = r.channel(rec::kJointStateSchema, "/wheels/joint_states");
  const std::uint16_t inputs = r.channel(rec::kSafetyInputsSchema, "/safety/inputs");
  rec::encode_run_info(r.buf(), kBoot, {"sim-diffbot", "square", 1, true});
  r.put(info, kBoot);
  rec::SafetyInputsReading released;
  released.stamp_ns = kBoot + 15'000'000;
  released.read_ok = true;
  rec::encode_safety_inputs(r.buf(), released);
  r.put(inputs, released.stamp_ns);
  for (int i = 1; i <= 300; ++i) r.put_wheels(wheels, kBoot + i * 10'000'000LL, 0.02 * i, 2.0);  // 3 s at 100 Hz, rolling forward
  return r.close();
}
}  // namespace

TEST(ReplayTimeOrigin, ABootStampedRecordingReplaysFromItsOwnFirstSecondWithItsInputsInForce) {
  const std::string dir = robot::test::make_temp_dir("replayorigin");
  ASSERT_EQ(write_boot_stamped_recording(dir + "/boot.mcap"), "");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", dir + "/boot.mcap", "--report", dir + "/rep", "--quiet"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  // From 5000 s (the whole second before the first message) to its last message at 5003.3 s.
  EXPECT_NE(p.err.find("replayed 3.3 s of"), std::string::npos) << p.err;
  const auto j = robot::test::JsonParser::parse(robot::test::read_file(dir + "/rep/report.json"));
  EXPECT_EQ(j["safety"]["estops"].num, 0) << p.err;
  EXPECT_NE(j["safety"]["state"].str, "estop_latched");
  EXPECT_FALSE(j["ground_truth"].b);
  EXPECT_GT(j["distance_travelled_m"].num, 0.5);  // the odometry of the wheels rolling 6 rad in those 3 s
}

// The recording stays mapped while it replays: --record onto it (or a hard link to it) is refused
// before anything is written, and the recording is left whole.
TEST(ReplayTimeOrigin, RecordingTheReplayOverItsOwnRecordingIsRefused) {
  const std::string dir = robot::test::make_temp_dir("replayorigin");
  ASSERT_EQ(write_boot_stamped_recording(dir + "/boot.mcap"), "");
  const std::string before = robot::test::read_file(dir + "/boot.mcap");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", dir + "/boot.mcap", "--record", dir + "/boot.mcap", "--quiet"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("is the recording being replayed"), std::string::npos) << p.err;
  ASSERT_EQ(::link((dir + "/boot.mcap").c_str(), (dir + "/alias.mcap").c_str()), 0);
  EXPECT_EQ(robot::test::run_args({ROBOTD_BIN, "--replay", dir + "/boot.mcap", "--record", dir + "/alias.mcap", "--quiet"}).exit_code, 2);
  EXPECT_EQ(robot::test::read_file(dir + "/boot.mcap"), before);
}
