// A recording stamped on the monotonic clock (a robot's, or a real-time run's: seconds since boot)
// replays from its own first second, not from 0: lockstep does not idle through the boot time, and
// the safety inputs are in force from the start (no e-stop latched for the silence before them).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/recording/mcap_writer.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

namespace rec = robot::recording;

namespace {
constexpr std::int64_t kBoot = 5'000'300'000'000LL;  // 5000.3 s after boot

std::string write_boot_stamped_recording(const std::string& path) {
  rec::McapWriter w;
  std::string err = w.open(path);
  if (!err.empty()) return err;
  auto channel = [&](const rec::RosSchema& s, const char* topic) { return w.add_channel(w.add_schema(s.name, "ros2msg", s.text), topic, "cdr"); };
  const std::uint16_t info = channel(rec::kRunInfoSchema, "/robotd/run_info");
  const std::uint16_t wheels = channel(rec::kJointStateSchema, "/wheels/joint_states");
  const std::uint16_t inputs = channel(rec::kSafetyInputsSchema, "/safety/inputs");
  std::vector<std::uint8_t> buf;
  std::uint32_t seq = 0;
  auto put = [&](std::uint16_t ch, std::int64_t t) { w.write(ch, ++seq, static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(), buf.size()); };
  rec::encode_run_info(buf, kBoot, {"sim-diffbot", "square", 1, true});
  put(info, kBoot);
  rec::SafetyInputsReading released;
  released.stamp_ns = kBoot + 15'000'000;
  released.read_ok = true;
  rec::encode_safety_inputs(buf, released);
  put(inputs, released.stamp_ns);
  const std::vector<std::string> names = {"left_wheel_joint", "right_wheel_joint"};
  for (int i = 1; i <= 300; ++i) {  // 3 s at 100 Hz, rolling forward
    const std::int64_t t = kBoot + i * 10'000'000LL;
    const double pos[2] = {0.02 * i, 0.02 * i}, vel[2] = {2, 2};
    rec::encode_joint_state(buf, t, names, pos, vel, 2);
    put(wheels, t);
  }
  return w.close();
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
