#pragma once
// Two CiA 402 wheel drives (left, right) as the robot's BaseDevice. Start-up over SDO (profile
// velocity mode, heartbeat producer time), NMT start, then each cycle: RPDO1 (controlword from the
// power state machine + target velocity) and SYNC out; TPDO1/TPDO2 (statusword, position, velocity)
// and heartbeats in. An EMCY, a heartbeat older than its timeout, TPDOs missing for N cycles or a
// bus-off put both drives into quick stop and latch a fault, reported in WheelState::fault, until
// request_recovery() (fault reset, re-enable) is called with the cause gone.
#include <cstdint>
#include <span>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/socketcan/can_socket.hpp"

namespace robot::drivers::canopen {

struct WheelDriveParams {
  std::uint8_t left_node = 1, right_node = 2;
  double counts_per_motor_rev = 4096;
  double gear_ratio = 20;                // motor revolutions per wheel revolution
  int left_sign = 1, right_sign = -1;    // mirrored mounting: forward is opposite motor directions
  double heartbeat_timeout_s = 0.3;      // producers send every 0.1 s
  int tpdo_missed_limit = 5;             // SYNC cycles without a TPDO before the drive counts as lost
  std::uint16_t device_id = 1;
};

class WheelDrives final : public hal::DeviceBase<hal::BaseDevice> {
 public:
  enum class Counter : std::uint8_t { SyncSent, TpdoMissed, Faults, Emcy, HeartbeatTimeouts, BusOff, SdoErrors, Recoveries, kCount };

  WheelDrives(const WheelDriveParams& p, socketcan::CanSocket& bus, const hal::Clock& clock);
  const char* name() const noexcept override { return "cia402_wheels"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status write(const hal::BaseCommand& cmd) noexcept override;
  hal::Status read(hal::WheelState& out) noexcept override;

  // Clears a latched fault if its cause is gone: fault reset, then the drives walk back up.
  bool request_recovery() noexcept;
  bool fault_latched() const { return fault_; }
  bool enabled() const;
  std::uint16_t last_emcy_code() const { return emcy_code_; }
  std::uint32_t last_sdo_abort() const { return sdo_abort_; }  // CiA 301 abort code of a refused set-up write
  bool running() const { return phase_ == Phase::Running; }

 private:
  void on_activate() noexcept override;
  void on_deactivate() noexcept override;
  struct Drive {
    std::uint8_t node = 0;
    int sign = 1;
    std::uint16_t statusword = 0;
    std::int32_t raw_position = 0;
    bool have_position = false;
    std::int64_t unwrapped = 0;  // counts, wrap-safe across the int32 range
    std::int32_t velocity = 0;
    hal::timestamp_ns last_heartbeat = 0;
    int missed = 0;
    bool tpdo_seen = false;
    PowerStateMachine psm;
  };
  enum class Phase : std::uint8_t { Configuring, Running };
  void latch(Counter why) noexcept;
  void configure_step(hal::timestamp_ns now) noexcept;
  void send_rpdo(const Drive& d, std::uint16_t cw, std::int32_t velocity) noexcept;
  std::int32_t to_counts_per_s(double wheel_radps, int sign) const noexcept;

  WheelDriveParams p_;
  socketcan::CanSocket& bus_;
  const hal::Clock& clock_;
  Drive drives_[2];
  SdoClient sdo_left_, sdo_right_;
  Phase phase_ = Phase::Configuring;
  int config_step_ = 0;
  bool fault_ = false;
  bool want_enable_ = false;
  std::uint16_t emcy_code_ = 0;
  std::uint32_t sdo_abort_ = 0;
  hal::timestamp_ns retry_at_ = 0;
  std::uint32_t seq_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"sync_sent", "tpdo_missed", "faults", "emcy", "heartbeat_timeouts", "bus_off", "sdo_errors", "recoveries"}};
};

}  // namespace robot::drivers::canopen
