#pragma once
// The frames `robot teach` and `robot repeat` read: a folder of images in name order, or a
// recording's camera channel (mono8 sensor_msgs/Image; /camera/forward/image unless another topic
// is given) with the recording's stamps and, when it was recorded beside the images, the camera's
// calibration (<namespace>/camera_info). A recording is read twice (once to count and size the
// frames, once to run them), never held in memory whole: a teach drive is hundreds of megabytes.
#include <cstdint>
#include <functional>
#include <string>

#include "app/path_following/image_sequence.hpp"
#include "app/recording/mcap_reader.hpp"
#include "estimation/path_following/pinhole_camera.hpp"

namespace robot::app {

struct SourceFrame {
  const std::uint8_t* pixels = nullptr;
  int width = 0, height = 0, stride = 0;
  std::int64_t stamp_ns = 0;  // a folder: 100 ms per image (KITTI's 10 frames/s)
  std::size_t index = 0;
};

class FrameSource {
 public:
  static constexpr const char* kDefaultTopic = "/camera/forward/image";
  // A folder or a .mcap file. Empty string, or what is wrong (naming the input).
  std::string open(const std::string& input, const std::string& topic = kDefaultTopic);
  std::size_t frames() const { return frames_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool recorded() const { return mcap_; }
  // The calibration recorded with the images, if any.
  const path_following::PinholeCamera* recorded_camera() const { return have_camera_ ? &camera_ : nullptr; }
  // Every frame in order; `fn` returns an empty string, or an error that ends the run and is returned.
  std::string for_each(const std::function<std::string(const SourceFrame&)>& fn);

 private:
  std::string input_, topic_;
  bool mcap_ = false;
  ImageSequence folder_;
  recording::McapReader reader_;
  std::size_t frames_ = 0;
  int width_ = 0, height_ = 0;
  bool have_camera_ = false;
  path_following::PinholeCamera camera_;
};

}  // namespace robot::app
