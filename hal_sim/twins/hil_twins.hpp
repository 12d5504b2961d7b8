#pragma once
// The devices of a hardware-in-the-loop run: the byte-level twins that robotd's real drivers talk
// to, coupled to the simulated world. Two CiA 402 drive nodes on a CAN socketpair move the
// simulated base (their commanded velocities drive it, its encoders become their position
// actual), an MTi on a pty streams the simulated IMU, and the scenario's e-stop drives an
// emulated GPIO line. Stepped by the simulator after the world, in one thread.
#include <cstdint>
#include <memory>
#include <string>

#include "drivers/gpio/emulated_lines.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sensors/sim_imu.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/twins/cia402_drive_twin.hpp"
#include "hal_sim/twins/mti_twin.hpp"

namespace robot::sim {

struct HilTwinParams {
  bool drive_twins = true;  // false: the drives run elsewhere (`robot hil-twins`), the base idles
  std::uint8_t left_node = 1, right_node = 2;
  double counts_per_motor_rev = 4096;
  double gear_ratio = 20;
  int left_sign = 1, right_sign = -1;
  std::string mti_link;  // where the MTi's pty appears; empty: no IMU twin
  MtiGeneration mti_generation = MtiGeneration::Mti300;  // the one the robot file's protocol names
  ImuSpec imu;
  std::uint64_t seed = 1;
  std::string estop_line = "ESTOP";
  bool estop_pressed_level = false;
  std::string motor_enable_line = "MOTOR_EN";
  std::string enable_line, reset_line, led_line;  // optional
};

class HilTwins {
 public:
  // Throws std::runtime_error if the bus or the pty cannot be made.
  HilTwins(const HilTwinParams& p, SimWorld& world);
  ~HilTwins();
  HilTwins(const HilTwins&) = delete;
  HilTwins& operator=(const HilTwins&) = delete;

  // The robot's end of the CAN bus; the caller owns it from then on (once).
  int take_robot_can_fd();
  drivers::gpio::EmulatedLines& lines() { return lines_; }
  const std::string& mti_path() const;
  // Brings the simulated base and IMU up; empty string or what failed.
  std::string start();
  void stop();
  void step(hal::timestamp_ns now) noexcept;

  Cia402DriveTwin* drives() { return drives_.get(); }
  MtiTwin* mti() { return mti_.get(); }

 private:
  void step_drives(hal::timestamp_ns now) noexcept;
  void step_imu(hal::timestamp_ns now) noexcept;
  HilTwinParams p_;
  SimWorld& world_;
  int robot_fd_ = -1;
  std::unique_ptr<Cia402DriveTwin> drives_;
  std::unique_ptr<MtiTwin> mti_;
  std::unique_ptr<SimImu> imu_;
  hal::Mailbox<GroundTruth>& truth_;
  drivers::gpio::EmulatedLines lines_;
  hal::ImuSample imu_sample_{};
  hal::timestamp_ns next_imu_ = -1;
  hal::timestamp_ns imu_captured_ns_ = -1;
  GroundTruth imu_truth_{};
  std::uint32_t seq_ = 0;
  double rad_per_count_;
};

}  // namespace robot::sim
