#pragma once
// The simulated base seen through the HAL: a BaseDevice whose write()/read() run in the base I/O
// loop while the physics runs in its own loop, so commands and encoder readings cross threads
// through mailboxes exactly as they would cross the CAN bus. Like a real drive it stops on its own
// when commands stop arriving (drive_timeout_s) and reports position in quantised counts.
#include <atomic>
#include <cstdint>
#include <span>

#include "drivers/hal/counters.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/device_base.hpp"
#include "hal_sim/diff_drive_model.hpp"

namespace robot::sim {

struct SimBaseParams {
  DiffDriveModelParams model;
  double drive_timeout_s = 0.5;
  double velocity_noise_radps = 0.01;  // noise on the drives' velocity-actual readings
  BasePose start;
  std::uint64_t seed = 1;
  std::uint16_t device_id = 1;
};

class SimBaseDevice final : public hal::DeviceBase<hal::BaseDevice> {
 public:
  enum class Counter : std::uint8_t { Commands, Readings, DriveTimeouts, NotActiveWrites, kCount };

  explicit SimBaseDevice(const SimBaseParams& p);

  const char* name() const noexcept override { return "sim_base"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status write(const hal::BaseCommand& cmd) noexcept override;
  hal::Status read(hal::WheelState& out) noexcept override;

  // Physics side (the simulator's loop): advances the model to `now`.
  void physics_step(hal::timestamp_ns now, double dt_s) noexcept;
  const DiffDriveTruth& truth() const { return model_.truth(); }
  const DiffDriveModelParams& params_model() const { return params_.model; }  // nominal geometry
  const DiffDriveGeometry& true_geometry() const { return model_.true_geometry(); }  // after configure()
  // The motors' power (motor-enable output): without it the wheels brake to a stop.
  void set_motor_power(bool on) noexcept { powered_.store(on, std::memory_order_relaxed); }

 private:
  void on_deactivate() noexcept override;  // a stop command: the drives halt
  SimBaseParams params_;
  DiffDriveModel model_;
  SimRng noise_;
  hal::Mailbox<hal::BaseCommand> commands_;    // base I/O loop -> physics
  hal::Mailbox<hal::WheelState> readings_;     // physics -> base I/O loop
  hal::BaseCommand active_cmd_{};
  hal::timestamp_ns last_cmd_rx_ns_ = 0;
  bool timed_out_ = true;
  std::atomic<bool> powered_{true};
  std::uint32_t reading_seq_ = 0;
  std::uint32_t last_read_seq_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"commands", "readings", "drive_timeouts", "writes_while_inactive"}};
};

}  // namespace robot::sim
