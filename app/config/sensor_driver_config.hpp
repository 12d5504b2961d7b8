#pragma once
// Which driver feeds each camera role of the robot file (`sensors.<role>.driver`), with the
// driver's own section beside it (`sensors.<role>.<driver>: {...}`):
//   mono_camera, forward_camera: sim | aravis | v4l2 | dc1394
//   stereo:                      sim | bumblebee2 (a FireWire stereo head through libdc1394)
//   tof:                         sim | sr3000
// The role's own keys (width_px, height_px, hfov_deg, distortion, rate_hz, position_m, rpy_deg)
// are the calibration whichever driver feeds it, and size the driver's images. `sim` is the
// simulated twin rendered from the scenario's world.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/aravis/aravis_params.hpp"
#include "drivers/dc1394/dc1394_params.hpp"
#include "drivers/sr3000/sr3000_params.hpp"
#include "drivers/v4l2/v4l2_params.hpp"

namespace robot::app {

class ConfigMap;

enum class SensorRole : std::uint8_t { Mono, Forward, Stereo, Tof };

struct SensorDriver {
  std::string driver = "sim";
  drivers::aravis::AravisParams aravis;
  drivers::v4l2::V4l2Params v4l2;
  drivers::dc1394::Dc1394Params dc1394;
  drivers::dc1394::Bumblebee2Params bumblebee2;
  drivers::sr3000::Sr3000Params sr3000;
  bool simulated() const { return driver == "sim"; }
};

struct SensorDrivers {
  SensorDriver mono, forward, stereo, tof;
  const SensorDriver& of(SensorRole r) const {
    return r == SensorRole::Mono ? mono : r == SensorRole::Forward ? forward : r == SensorRole::Stereo ? stereo : tof;
  }
  bool any_real() const { return !mono.simulated() || !forward.simulated() || !stereo.simulated() || !tof.simulated(); }
};

const char* role_key(SensorRole r);
// The drivers a role can take, in the order the messages list them.
const std::vector<std::string>& drivers_for(SensorRole r);

// The role's geometry as read from its own keys, which sizes and stamps the driver's images.
struct RoleGeometry {
  int width = 0, height = 0;
  double rate_hz = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // the (rectified, for stereo) pinhole of the role
  double modulation_hz = 0;               // tof
};

// Reads `driver` and the driver's section from one role's map (called by read_sensors before the
// map's finish()). A driver the role cannot take, or an unknown one, is an error naming the
// file, line and key.
void read_sensor_driver(ConfigMap& role, SensorRole r, const RoleGeometry& g, SensorDriver& out);

}  // namespace robot::app
