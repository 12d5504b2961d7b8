// What a replayed pipeline needs and the recording lacks is an error naming the channel (exit 2),
// never a pipeline that silently does not run.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/recording/mcap_writer.hpp"
#include "app/recording/ros_messages.hpp"
#include "tests/support/run_process.hpp"

namespace rec = robot::recording;

namespace {
// A recording of `scenario` (tof_square: a robot with a ToF camera and an IMU) holding wheels and
// IMU samples but, if `with_tof` is false, no ToF channel, and no camera channel at all.
std::string write_recording(const std::string& path, bool with_tof, const char* scenario = "tof_square") {
  rec::McapWriter w;
  std::string err = w.open(path);
  if (!err.empty()) return err;
  auto channel = [&](const rec::RosSchema& s, const char* topic) { return w.add_channel(w.add_schema(s.name, "ros2msg", s.text), topic, "cdr"); };
  const std::uint16_t info = channel(rec::kRunInfoSchema, "/robotd/run_info");
  const std::uint16_t wheels = channel(rec::kJointStateSchema, "/wheels/joint_states");
  const std::uint16_t imu = channel(rec::kImuSchema, "/imu");
  const std::uint16_t depth = with_tof ? channel(rec::kImageSchema, "/tof/depth") : 0;
  std::vector<std::uint8_t> buf;
  std::uint32_t seq = 0;
  rec::encode_run_info(buf, 0, {"sim-diffbot", scenario, 3, true});
  w.write(info, ++seq, 0, 0, buf.data(), buf.size());
  const std::vector<std::string> names = {"left_wheel_joint", "right_wheel_joint"};
  for (int i = 1; i <= 100; ++i) {
    const std::int64_t t = i * 10'000'000LL;
    const double pos[2] = {0.01 * i, 0.01 * i}, vel[2] = {1, 1};
    rec::encode_joint_state(buf, t, names, pos, vel, 2);
    w.write(wheels, ++seq, static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(), buf.size());
    robot::hal::ImuSample s;
    s.timestamp_ns = t;
    s.acceleration_mps2[2] = 9.81;
    rec::encode_imu(buf, s, "imu_link", 1e-6, 1e-4);
    w.write(imu, ++seq, static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(), buf.size());
    if (with_tof && i % 4 == 0) {
      const std::uint16_t px[4] = {1, 2, 3, 4};
      rec::encode_image(buf, t, "tof_optical", 2, 1, "32FC1", 8, reinterpret_cast<const std::uint8_t*>(px));
      w.write(depth, ++seq, static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t), buf.data(), buf.size());
    }
  }
  return w.close();
}
}  // namespace

TEST(ReplayChannels, ARecordingWithoutTheToFChannelsTheToFPipelineNeedsExitsTwoNamingTheChannel) {
  const std::string path = robot::test::make_temp_dir("replaych") + "/no_tof.mcap";
  ASSERT_EQ(write_recording(path, false), "");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", path, "--quiet"});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_NE(p.err.find("the tof_odometry pipeline needs /tof/depth, which " + path + " does not have"), std::string::npos) << p.err;
}

TEST(ReplayChannels, ARecordingMissingOneOfTheToFChannelsIsRefusedNamingIt) {
  const std::string path = robot::test::make_temp_dir("replaych") + "/no_cal.mcap";
  ASSERT_EQ(write_recording(path, true), "");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", path, "--quiet"});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_NE(p.err.find("/tof/amplitude"), std::string::npos) << p.err;
}

TEST(ReplayChannels, PersonFollowingOnARecordingWithoutTheStereoImagesIsRefusedNamingThem) {
  const std::string path = robot::test::make_temp_dir("replaych") + "/no_stereo.mcap";
  ASSERT_EQ(write_recording(path, false, "follow"), "");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", path, "--quiet"});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_NE(p.err.find("the person_following pipeline needs /stereo/left/image, which " + path + " does not have"), std::string::npos)
      << p.err;
}

TEST(ReplayChannels, TeachingFromARecordingWithoutTheForwardCameraIsRefusedNamingIt) {
  const std::string dir = robot::test::make_temp_dir("replaych");
  ASSERT_EQ(write_recording(dir + "/no_fwd.mcap", false, "teach_repeat"), "");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--replay", dir + "/no_fwd.mcap", "--teach", dir + "/map", "--quiet"});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_NE(p.err.find("the teach_repeat pipeline needs /camera/forward/image"), std::string::npos) << p.err;
}
