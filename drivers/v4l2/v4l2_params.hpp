#pragma once
// What the robot file says about a USB (UVC) camera driven through V4L2.
#include <cstdint>
#include <string>

namespace robot::drivers::v4l2 {

struct V4l2Params {
  std::string device = "/dev/video0";
  std::string pixel_format = "YUYV";  // YUYV or GREY, turned into grey
  int width = 640, height = 480;      // asked for; the device's choice is read back (and must fit)
  double frame_rate_hz = 30;
  int buffers = 4;                    // asked of REQBUFS (the device may give fewer; at least 2)
  int pool_slots = 4;
  int poll_timeout_ms = 100;          // one poll() waits at most this long
  double lost_after_s = 1.0;          // no frame for this long while streaming: start over
  double reopen_interval_s = 0.5;
  std::uint16_t device_id = 70;
};

}  // namespace robot::drivers::v4l2
