#pragma once
// What the robot file says about a FireWire IIDC camera (a FireFly, a Marlin: mono) or a
// Bumblebee2 stereo head, driven through libdc1394.
#include <array>
#include <cstdint>

#include "drivers/dc1394/dc1394_bus.hpp"

namespace robot::drivers::dc1394 {

struct Dc1394Params {
  std::uint64_t guid = 0;  // 0: the first camera on the bus
  int unit = -1;           // -1: any unit of that GUID
  VideoSetup video;
  int dma_buffers = 8;     // the DMA ring
  int pool_slots = 4;      // frames handed to consumers (drop-oldest)
  int poll_timeout_ms = 100;
  double exposure_us = 0;  // moves the stamp to mid-exposure (0: unknown, ignored)
  double lost_after_s = 1.0;          // no frame for this long while streaming: start over
  double reconnect_interval_s = 0.5;
  bool own_thread = true;  // false: the caller runs poll() (tests)
  std::uint16_t device_id = 80;
};

// One raw camera of a stereo head: pinhole intrinsics, distortion (OpenCV's k1 k2 p1 p2 k3) and the
// rectifying rotation R (row-major; rectified ray = R * raw ray, OpenCV stereoRectify's R1/R2).
struct RawCameraCalibration {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};
  std::array<double, 9> rectify_rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// The rectified pinhole both images are resampled into (OpenCV's P1/P2 without the baseline term).
struct RectifiedCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct Bumblebee2Params {
  Dc1394Params camera;  // video: Format7 Raw16 (or Mono16) at the sensor's size
  // Which half of each 16-bit word is the right camera. A Bumblebee2 sends the right image's pixel
  // in the first byte (Point Grey's examples de-interleave it as right first, then left).
  bool right_first = true;
  RawCameraCalibration left, right;
  RectifiedCamera rectified;
  std::uint16_t device_id = 81;
};

}  // namespace robot::drivers::dc1394
