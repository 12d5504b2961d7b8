#pragma once
// The devices of one robot as the core and the pipelines see them: HAL interfaces, each sensor
// with the calibration that goes with it. Filled once at start-up from the two providers — the
// drivers (real devices, or hal_sim's byte-level twins under HIL: RobotDevices) and the simulated
// world (SimSensorSuite) — a driver winning over the simulation for the same slot. A slot the
// robot lacks stays null. On a hardware robot the simulated world provides nothing
// (check_real_devices refuses a file that would let it).
#include <Eigen/Geometry>

#include "app/config/robot_config.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/device.hpp"
#include "estimation/render/camera_model.hpp"

namespace robot::app {

class RobotDevices;
class SimSensorSuite;

struct CameraCalibration {
  render::CameraIntrinsics intrinsics;
  Eigen::Isometry3d base_to_optical = Eigen::Isometry3d::Identity();
};

struct CameraSlot {
  hal::CameraDevice* device = nullptr;
  CameraCalibration calibration;
  double rate_hz = 0;
};

struct StereoSlot {
  hal::StereoCameraDevice* device = nullptr;
  CameraCalibration left;  // the right camera sits baseline_m along the left one's +x
  double baseline_m = 0;
  double rate_hz = 0;
};

struct TofSlot {
  hal::TofDevice* device = nullptr;
  CameraCalibration calibration;
  double rate_hz = 0;
};

struct ImuSlot {
  hal::ImuDevice* device = nullptr;
  Eigen::Isometry3d base_to_imu = Eigen::Isometry3d::Identity();
  double rate_hz = 0;
  bool from_driver = false;  // the MTi driver (its samples are already in base_link: REP-103)
};

struct DeviceSet {
  hal::BaseDevice* base = nullptr;
  hal::DigitalInputDevice* inputs = nullptr;
  ImuSlot imu;
  TofSlot tof;
  CameraSlot mono, forward;
  StereoSlot stereo;
};

DeviceSet assemble_devices(const RobotConfig& cfg, RobotDevices& drivers, SimSensorSuite& sim);

}  // namespace robot::app
