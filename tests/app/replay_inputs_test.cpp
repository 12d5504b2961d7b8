// The safety inputs are recorded as the control loop read them and come back on replay: each read
// holds the last recorded change, a recorded failed read fails again, and before the first reading
// the lines hold its level (no e-stop the live run never had).
#include <gtest/gtest.h>

#include <vector>

#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"
#include "app/replay/replay_devices.hpp"
#include "app/replay/replay_log.hpp"
#include "drivers/hal/clock.hpp"
#include "tests/support/run_process.hpp"
#include "tests/support/test_recording.hpp"

namespace rec = robot::recording;
namespace hal = robot::hal;
using robot::app::RecordedInputs;
using robot::app::ReplayDigitalInputs;

TEST(SafetyInputsMessage, RoundTripsEveryFieldAndACutMessageIsUndecodable) {
  rec::SafetyInputsReading r;
  r.stamp_ns = 1'234'567'891;
  r.read_ok = true;
  r.inputs.sequence = 77;
  r.inputs.device_id = 3;
  r.inputs.estop_pressed = true;
  r.inputs.enable_switch = false;
  r.inputs.reset_button = true;
  std::vector<std::uint8_t> buf;
  rec::encode_safety_inputs(buf, r);
  rec::SafetyInputsReading d;
  ASSERT_TRUE(rec::decode_safety_inputs(buf.data(), buf.size(), d));
  EXPECT_EQ(d.stamp_ns, r.stamp_ns);
  EXPECT_TRUE(d.read_ok);
  EXPECT_EQ(d.inputs.sequence, 77u);
  EXPECT_EQ(d.inputs.device_id, 3u);
  EXPECT_TRUE(d.inputs.estop_pressed);
  EXPECT_FALSE(d.inputs.enable_switch);
  EXPECT_TRUE(d.inputs.reset_button);
  std::int64_t stamp = 0;
  EXPECT_EQ(rec::check_message(rec::kSafetyInputsSchema.name, "cdr", buf.data(), buf.size(), &stamp), rec::MessageCheck::Decoded);
  EXPECT_EQ(stamp, r.stamp_ns);
  EXPECT_EQ(rec::check_message(rec::kSafetyInputsSchema.name, "cdr", buf.data(), buf.size() - 2), rec::MessageCheck::Undecodable);
  std::vector<std::uint8_t> bad = buf;
  bad[bad.size() - 3] = 7;  // a bool that is neither 0 nor 1
  EXPECT_FALSE(rec::decode_safety_inputs(bad.data(), bad.size(), d));
}

TEST(ReplayDigitalInputs, HoldsTheLastRecordedChangeAndFailsWhereTheLiveReadFailed) {
  const auto ms = [](int v) { return static_cast<hal::timestamp_ns>(v) * 1'000'000; };
  std::vector<RecordedInputs> changes(3);
  changes[0].timestamp_ns = ms(10);
  changes[0].read_ok = true;
  changes[1].timestamp_ns = ms(50);
  changes[1].read_ok = true;
  changes[1].inputs.estop_pressed = true;
  changes[2].timestamp_ns = ms(60);
  changes[2].read_ok = false;
  hal::SimClock clock(ms(5));
  ReplayDigitalInputs dev(changes, clock);
  hal::DigitalInputs di;
  EXPECT_EQ(dev.read(di), hal::Status::NotConfigured);
  ASSERT_EQ(dev.configure(), hal::Status::Ok);
  ASSERT_EQ(dev.activate(), hal::Status::Ok);
  changes[0].inputs.enable_switch = false;
  // Before the first reading: its level (the replay's clock may start before the recording does).
  ASSERT_EQ(dev.read(di), hal::Status::Ok);
  EXPECT_FALSE(di.enable_switch);
  changes[0].inputs.enable_switch = true;
  clock.advance_to(ms(10));
  ASSERT_EQ(dev.read(di), hal::Status::Ok);
  EXPECT_FALSE(di.estop_pressed);
  clock.advance_to(ms(49));
  ASSERT_EQ(dev.read(di), hal::Status::Ok);  // held between changes
  EXPECT_FALSE(di.estop_pressed);
  EXPECT_EQ(di.timestamp_ns, ms(49));
  clock.advance_to(ms(50));
  ASSERT_EQ(dev.read(di), hal::Status::Ok);
  EXPECT_TRUE(di.estop_pressed);
  clock.advance_to(ms(75));
  EXPECT_EQ(dev.read(di), hal::Status::Fault);
  EXPECT_EQ(dev.read(di), hal::Status::Fault);
  EXPECT_EQ(dev.set_motor_enable(false), hal::Status::Ok);
}

// A change of the safety lines cannot be skipped as a wheel reading can (the e-stop press would
// vanish from the replay): a message that does not decode, or a channel of another type, refuses the
// recording.
TEST(ReplayLog, ASafetyInputsMessageThatDoesNotDecodeRefusesTheRecording) {
  const std::string dir = robot::test::make_temp_dir("replayinputs");
  auto write = [&](const std::string& path, const rec::RosSchema& schema, bool corrupt_second) {
    robot::test::TestRecording r;
    EXPECT_EQ(r.open(path), "");
    const std::uint16_t wheels = r.channel(rec::kJointStateSchema, "/wheels/joint_states");
    const std::uint16_t inputs = r.channel(schema, "/safety/inputs");
    for (int i = 1; i <= 100; ++i) r.put_wheels(wheels, i * 10'000'000LL, 0.01 * i, 1.0);
    for (int k = 0; k < 2; ++k) {
      rec::SafetyInputsReading s;
      s.stamp_ns = (10 + 40 * k) * 10'000'000LL;
      s.read_ok = true;
      s.inputs.estop_pressed = k == 1;
      rec::encode_safety_inputs(r.buf(), s);
      if (k == 1 && corrupt_second) r.buf()[r.buf().size() - 3] = 2;  // estop_pressed neither 0 nor 1
      r.put(inputs, s.stamp_ns);
    }
    EXPECT_EQ(r.close(), "");
  };
  robot::app::ReplayLog log;
  write(dir + "/good.mcap", rec::kSafetyInputsSchema, false);
  ASSERT_EQ(robot::app::load_replay_log(dir + "/good.mcap", log), "");
  ASSERT_EQ(log.inputs.size(), 2u);
  EXPECT_TRUE(log.inputs[1].inputs.estop_pressed);
  write(dir + "/bad.mcap", rec::kSafetyInputsSchema, true);
  EXPECT_EQ(robot::app::load_replay_log(dir + "/bad.mcap", log),
            dir + "/bad.mcap: message 2 on /safety/inputs does not decode: the recording is corrupt (the safety inputs would replay wrong)");
  write(dir + "/other.mcap", rec::kStringSchema, false);
  EXPECT_NE(robot::app::load_replay_log(dir + "/other.mcap", log).find("/safety/inputs is std_msgs/msg/String"), std::string::npos);
}
