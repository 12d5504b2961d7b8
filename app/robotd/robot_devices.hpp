#pragma once
// The devices robotd drives, chosen by the robot file: the simulated base and inputs (`--sim`), or
// the real drivers (CiA 402 wheels over SocketCAN, Xsens MTi over serial, GPIO safety lines, the
// camera roles' drivers: CameraDrivers) — against real hardware, or, with `hil.enabled`, against
// hal_sim's byte-level twins.
#include <memory>
#include <string>
#include <vector>

#include "app/config/robot_config.hpp"
#include "app/robotd/camera_drivers.hpp"
#include "drivers/canopen/wheel_drives.hpp"
#include "drivers/gpio/gpio_lines.hpp"
#include "drivers/gpio/safety_io.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/socketcan/can_socket.hpp"
#include "drivers/xsens/xsens_mti.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/twins/hil_twins.hpp"

namespace robot::app {

class RobotDevices {
 public:
  // Builds every device; throws std::runtime_error if a twin cannot be made.
  RobotDevices(const RobotConfig& cfg, sim::SimWorld& world, const hal::Clock& clock);
  ~RobotDevices();
  RobotDevices(const RobotDevices&) = delete;
  RobotDevices& operator=(const RobotDevices&) = delete;

  // Opens and activates everything; empty string or what failed (device and reason).
  std::string start();
  // Stops the base (zero command, then deactivation) and every other device; true if the zero
  // command was accepted.
  bool stop();

  hal::BaseDevice& base() { return *base_; }
  hal::DigitalInputDevice& inputs() { return *inputs_; }
  drivers::xsens::XsensMti* imu() { return mti_.get(); }
  sim::HilTwins* hil() { return hil_.get(); }
  const hal::Device& base_device() const { return *base_; }
  const hal::Device* imu_device() const { return mti_.get(); }
  const hal::Device& input_device() const { return *inputs_; }
  drivers::canopen::WheelDrives* wheel_drives() { return wheels_.get(); }
  CameraDrivers& cameras() { return cameras_; }
  const CameraDrivers& cameras() const { return cameras_; }
  // A device that refused for good what the robot file describes (a drive with another identity):
  // why, or null. Read from any thread while the loops run; robotd stops with exit 1.
  const char* fatal_error() const { return wheels_ ? wheels_->refusal() : nullptr; }

 private:
  const RobotConfig& cfg_;
  sim::SimWorld& world_;
  std::unique_ptr<sim::HilTwins> hil_;
  std::unique_ptr<drivers::socketcan::CanSocket> can_;
  std::unique_ptr<drivers::canopen::WheelDrives> wheels_;
  std::unique_ptr<drivers::xsens::XsensMti> mti_;
  std::unique_ptr<drivers::gpio::GpioLines> gpio_lines_;  // libgpiod on the robot
  std::unique_ptr<drivers::gpio::SafetyIo> safety_io_;
  hal::BaseDevice* base_ = nullptr;
  hal::DigitalInputDevice* inputs_ = nullptr;
  CameraDrivers cameras_;
};

}  // namespace robot::app
