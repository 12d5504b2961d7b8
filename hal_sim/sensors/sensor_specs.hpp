#pragma once
// Simulated sensors, configured like their real counterparts.
#include <cmath>
#include <string>
#include <vector>

#include "estimation/render/camera_model.hpp"
#include "hal_sim/sensors/sensor_mount.hpp"

namespace robot::sim {

struct CameraSpec {
  bool enabled = false;
  std::string name = "camera";
  int width = 640, height = 480;
  double hfov_rad = 1.0;
  double rate_hz = 15;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  double noise_std = 1.5;   // grey levels
  double exposure_s = 0.008;
  int motion_blur_samples = 1;  // > 1: average this many renders across the exposure
  // The body's roll and pitch that the wheel odometry never sees: vibration (two seeded sinusoids
  // per axis, this amplitude at and above vibration_full_speed_mps, less when slower, none at
  // rest) and pitching under acceleration and braking (nose up when accelerating).
  double vibration_deg = 0;
  double vibration_full_speed_mps = 0.3;
  double pitch_per_accel_deg_per_mps2 = 0;
  Mount mount;
  std::uint16_t device_id = 10;

  render::CameraIntrinsics intrinsics() const {
    render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(width, height, hfov_rad);
    k.k1 = k1; k.k2 = k2; k.p1 = p1; k.p2 = p2; k.k3 = k3;
    return k;
  }
};

struct StereoSpec {
  bool enabled = false;
  std::string name = "stereo";
  int width = 320, height = 240;
  double hfov_rad = 1.1;
  double rate_hz = 12.5;
  double baseline_m = 0.12;  // right camera sits baseline_m to the left camera's right
  double noise_std = 1.5;
  Mount mount;               // the left camera
  std::uint16_t device_id = 20;
};

struct TofEpisode {
  double at_s = 0, duration_s = 1;
  std::string kind = "multipath";  // multipath | flying_pixels | blackout (no frames at all)
  double strength = 1.0;
};

struct TofSpec {
  bool enabled = false;
  std::string name = "tof";
  int width = 176, height = 144;
  double hfov_rad = 47.5 * 3.14159265358979 / 180, vfov_rad = 39.6 * 3.14159265358979 / 180;
  double rate_hz = 25;
  double modulation_hz = 20e6;       // distances wrap at c / (2 f) = 7.49 m
  double amplitude_at_1m = 20000;    // amplitude of a white surface seen head-on at 1 m
  double min_amplitude = 300;        // below this the pixel is invalid
  double depth_noise_m = 0.008;      // 1-sigma range noise at amplitude_at_1m; grows as 1/sqrt(amplitude)
  Mount mount;
  std::vector<TofEpisode> episodes;
  std::uint16_t device_id = 30;

  // Square pixels are not assumed: the vertical field of view sets fy.
  render::CameraIntrinsics intrinsics() const {
    render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(width, height, hfov_rad);
    k.fy = 0.5 * height / std::tan(0.5 * vfov_rad);
    return k;
  }
};

struct ImuSpec {
  bool enabled = false;
  std::string name = "imu";
  double rate_hz = 100;
  double gyro_noise_density = 0.0011;    // rad/s/sqrt(Hz)  (MTi-class)
  double gyro_bias_walk = 0.0002;        // rad/s/sqrt(s)
  double gyro_bias_initial = 0.002;      // rad/s, 1-sigma per axis at start
  double accel_noise_density = 0.0008;   // m/s^2/sqrt(Hz)
  double accel_bias_walk = 0.0004;       // m/s^2/sqrt(s)
  double gyro_range_radps = 5.2;         // 300 deg/s
  double accel_range_mps2 = 50;
  Mount mount;
  std::uint16_t device_id = 40;
};

struct SensorSpecs {
  SensorSpecs() {
    mono.name = "mono_camera";
    mono.device_id = 10;
    forward.name = "forward_camera";
    forward.device_id = 11;
  }
  CameraSpec mono;      // the tilted obstacle-detection camera
  CameraSpec forward;   // the path-following camera
  StereoSpec stereo;
  TofSpec tof;
  ImuSpec imu;
};

}  // namespace robot::sim
