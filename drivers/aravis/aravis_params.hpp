#pragma once
// What the robot file says about a GigE Vision camera driven through Aravis.
#include <cstdint>
#include <string>

namespace robot::drivers::aravis {

struct AravisParams {
  // Aravis device id ("Aravis-GV01", vendor-model-serial), a serial-based name or an IP address;
  // empty: the first camera found.
  std::string camera;
  // Mono8, Mono16, or one of the 8-bit Bayer layouts (BayerRG8, BayerGR8, BayerGB8, BayerBG8),
  // which the driver turns into grey.
  std::string pixel_format = "Mono8";
  int roi_x = 0, roi_y = 0;
  int width = 0, height = 0;  // 0: the camera's current region (read at the first connection)
  double frame_rate_hz = 30;
  double exposure_us = 0;     // 0: leave the camera's setting
  double gain_db = -1;        // < 0: leave the camera's setting
  bool packet_socket = true;  // forced off on loopback, where it delivers nothing
  int stream_buffers = 8;     // pushed once per connection, always re-pushed
  int pool_slots = 4;         // frames handed to consumers (drop-oldest)
  double pop_timeout_s = 0.1; // one poll() waits at most this long for a frame
  double lost_after_s = 1.0;  // no frame for this long while streaming: the camera is gone
  double reconnect_interval_s = 0.5;
  bool own_thread = true;     // false: the caller runs poll() (tests count its allocations)
  std::uint16_t device_id = 60;
};

}  // namespace robot::drivers::aravis
