// `robot teach` and `robot repeat` on recordings: the KITTI sample's two cameras written to MCAP as
// mono8 images (the left on /camera/forward/image with its camera_info, the right on another topic)
// give the same map and the same repeat, frame for frame, as the image folders; a recording
// without images on the topic says which topic has them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "app/path_following/image_sequence.hpp"
#include "app/path_following/path_following_commands.hpp"
#include "app/recording/ros_messages.hpp"
#include "tests/support/shared_data.hpp"
#include "tests/support/test_recording.hpp"

namespace robot::app {
namespace {

namespace rec = robot::recording;

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))).string();
}

// The folder's images on `topic` at 10 frames/s, and the camera of calib.txt beside them.
void write_recording(const std::string& folder, const std::string& calib, const std::string& topic, const std::string& path) {
  ImageSequence seq;
  ASSERT_EQ(seq.open(folder), "");
  test::TestRecording r;
  ASSERT_EQ(r.open(path), "");
  const std::uint16_t images = r.channel(rec::kImageSchema, topic.c_str());
  const std::string info_topic = topic.substr(0, topic.rfind('/')) + "/camera_info";
  const std::uint16_t info = r.channel(rec::kCameraInfoSchema, info_topic.c_str());
  sim::GreyImage img;
  for (std::size_t i = 0; i < seq.files.size(); ++i) {
    ASSERT_EQ(seq.load(i, img), "");
    const std::int64_t t = static_cast<std::int64_t>(i) * 100'000'000;
    if (i == 0) {
      path_following::PinholeCamera cam;
      ASSERT_EQ(read_kitti_camera(calib, img.width, img.height, cam), "");
      rec::CameraInfo ci;
      ci.width = static_cast<std::uint32_t>(img.width);
      ci.height = static_cast<std::uint32_t>(img.height);
      ci.fx = cam.fx;
      ci.fy = cam.fy;
      ci.cx = cam.cx;
      ci.cy = cam.cy;
      rec::encode_camera_info(r.buf(), t, "camera", ci);
      r.put(info, t);
    }
    rec::encode_image(r.buf(), t, "camera", img.width, img.height, "mono8", img.width, img.pixels.data());
    r.put(images, t);
  }
  ASSERT_EQ(r.close(), "");
}

TEST(McapTeachRepeat, RecordingsGiveTheSameMapAndRepeatAsTheImageFolders) {
  if (const std::string missing = test::kitti_seq_a_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const std::string d = test::kitti_seq_a_dir();
  const std::string left = temp("kitti_left") + ".mcap", right = temp("kitti_right") + ".mcap";
  write_recording(d + "/image_0", d + "/calib.txt", "/camera/forward/image", left);
  write_recording(d + "/image_1", d + "/calib.txt", "/camera/right/image", right);

  TeachRun from_folder, from_mcap;
  bool input_error = false;
  ASSERT_EQ(run_teach(d + "/image_0", d + "/calib.txt", 0, temp("map_folder"), from_folder, input_error), "");
  // No --calib: the camera comes from the recorded camera_info.
  ASSERT_EQ(run_teach(left, "", 0, temp("map_mcap"), from_mcap, input_error), "");
  EXPECT_EQ(from_mcap.frames, 51);
  ASSERT_EQ(from_mcap.map.keys.size(), from_folder.map.keys.size());
  EXPECT_EQ(from_mcap.segment_points, from_folder.segment_points);
  for (std::size_t k = 0; k < from_mcap.map.keys.size(); ++k) EXPECT_EQ(from_mcap.map.keys[k].frame_index, from_folder.map.keys[k].frame_index);
  EXPECT_DOUBLE_EQ(from_mcap.map.camera.fx, from_folder.map.camera.fx);

  RepeatRun rf, rm;
  ASSERT_EQ(run_repeat(d + "/image_1", temp("map_folder"), -1, rf), "");
  ASSERT_EQ(run_repeat(right, temp("map_mcap"), -1, rm, "/camera/right/image"), "");
  ASSERT_EQ(rm.per_frame.size(), rf.per_frame.size());
  EXPECT_EQ(rm.localised_frames, rf.localised_frames);
  EXPECT_GE(rm.localised_frames, 51);
  for (std::size_t i = 0; i < rm.per_frame.size(); ++i) {
    EXPECT_EQ(rm.per_frame[i].prev_node, rf.per_frame[i].prev_node) << i;
    EXPECT_EQ(rm.per_frame[i].stamp_ns, static_cast<std::int64_t>(i) * 100'000'000) << i;
    EXPECT_DOUBLE_EQ(rm.per_frame[i].steering_rad, rf.per_frame[i].steering_rad) << i;  // 10 frames/s either way
  }

  // The right camera's recording read at the default topic: an error that names the one it has.
  RepeatRun none;
  const std::string err = run_repeat(right, temp("map_mcap"), -1, none);
  EXPECT_NE(err.find("0 images on /camera/forward/image"), std::string::npos) << err;
  EXPECT_NE(err.find("--topic /camera/right/image"), std::string::npos) << err;
}

}  // namespace
}  // namespace robot::app
