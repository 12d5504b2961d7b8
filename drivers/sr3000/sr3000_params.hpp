#pragma once
// What the robot file says about an SR3000 (app/config's tof keys fill this).
#include <cstdint>
#include <string>

namespace robot::drivers::sr3000 {

struct Sr3000Params {
  std::string name = "tof";
  std::string library = "libmesasr.so";  // a path, or a name the dynamic loader searches for
  unsigned int serial = 0;               // 0: the first SR3000 on USB
  double modulation_hz = 20e6;           // 40, 30, 21, 20 or 19 MHz; sets the wrap distance
  double integration_time_ms = 10.0;     // 0.2 .. 51.2 ms in 0.2 ms steps
  bool auto_exposure = false;            // the library adjusts the integration time itself
  int timeout_ms = 3000;                 // USB read/write timeout inside the library
  double amplitude_threshold = 300;      // pixels with a weaker return are invalid (NaN depth)
  // Intrinsics of the 176 x 144 sensor: the camera measures range along each pixel's ray, the
  // ToF frame carries z depth, and the ray of a pixel is (x - cx) / fx, (y - cy) / fy, 1.
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::size_t pool_slots = 4;
  int failures_before_reset = 3;   // consecutive failed acquisitions before the camera is closed
  int reopen_interval_ms = 500;    // how often a closed (unplugged) camera is looked for again
  std::uint16_t device_id = 30;
};

}  // namespace robot::drivers::sr3000
