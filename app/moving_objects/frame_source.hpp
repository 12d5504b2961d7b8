#pragma once
// Frames for `robot detect-motion`: a video file (OpenCV videoio), a directory of images (sorted by
// name) or an MCAP recording of robotd (its stereo left, mono or forward camera, in that order).
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace robot::app::moving_objects_tools {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame as 8-bit grey; false at the end. Throws ToolInputError on a damaged frame.
  virtual bool next(cv::Mat& grey, std::int64_t& stamp_ns) = 0;
  virtual double rate_hz() const = 0;
  virtual std::string describe() const = 0;
};

// Opens path (throws ToolInputError naming it and what is wrong).
std::unique_ptr<FrameSource> open_frames(const std::string& path);

}  // namespace robot::app::moving_objects_tools
