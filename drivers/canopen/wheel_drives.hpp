#pragma once
// Two CiA 402 wheel drives (left, right) as the robot's BaseDevice. Start-up: NMT pre-operational
// to our nodes only, and once each node's heartbeat says it is pre-operational (or a heartbeat
// timeout passed: a drive whose heartbeat is off) the SDO set-up of drive_setup.hpp (identity
// check, profile velocity mode read back, the drives' own fail-safe: a consumer of robotd's
// heartbeat (0x1016), an RPDO deadline (0x1400 sub 5) and quick stop as the communication-loss
// reaction (0x6007), so the wheels stop by themselves if robotd dies; unused PDOs off, PDO
// mapping), then NMT start, again waiting for the heartbeat to say operational. Then each cycle:
// RPDO1 (controlword + target velocity), SYNC and, when due, our heartbeat out; TPDO1/TPDO2
// (statusword, position, velocity), heartbeats and EMCY in.
// A start-up write that times out or is refused, or a mode the drive does not take in time, is
// retried every second without latching (the drives are not enabled until it succeeds: a slowly
// booting drive just comes up later). A drive whose identity is not the robot file's is refused
// for good (refusal(): robotd exits 1).
// A fault-class EMCY (error register bit 0), a drive in Fault, a heartbeat older than its timeout,
// TPDOs missing for N cycles, a node that rebooted or left operational, or a bus-off put both
// drives into quick stop and latch a fault (WheelState::fault). A rebooted node gets the whole
// set-up again at once; the fault stays latched until an operator reset reaches request_recovery()
// (through BaseCommand::fault_reset) with the cause gone. Warning-class EMCYs are counted only.
#include <atomic>
#include <cstdint>
#include <span>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/drive_setup.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/canopen/wheel_drive_params.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/socketcan/can_socket.hpp"

namespace robot::drivers::canopen {


class WheelDrives final : public hal::DeviceBase<hal::BaseDevice> {
 public:
  enum class Counter : std::uint8_t {
    SyncSent, TpdoMissed, Faults, Emcy, HeartbeatTimeouts, BusOff, SdoErrors, Recoveries, EmcyWarnings, NodeReboots,
    RecoveriesRefused, FoundStopped, ModeMismatch, WrongDevice, kCount
  };

  WheelDrives(const WheelDriveParams& p, socketcan::CanSocket& bus, const hal::Clock& clock);
  const char* name() const noexcept override { return "cia402_wheels"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status write(const hal::BaseCommand& cmd) noexcept override;
  hal::Status read(hal::WheelState& out) noexcept override;

  // Clears a latched fault if its cause is gone: fault reset, then the drives walk back up.
  // Refused (false) while a drive is lost, the bus is off or the set-up is still running.
  bool request_recovery() noexcept;
  bool configuring() const { return phase_ == Phase::Configuring; }
  bool fault_latched() const { return fault_; }
  bool enabled() const;
  std::uint16_t last_emcy_code() const { return emcy_code_; }
  std::uint8_t last_emcy_register() const { return emcy_register_; }
  std::uint32_t last_sdo_abort() const { return sdo_abort_; }  // CiA 301 abort code of a refused set-up write
  bool running() const { return phase_ == Phase::Running; }
  // Set (once, for good) when a node is not the drive the robot file names: which node, and both
  // identities. Null otherwise. Safe to read from another thread.
  const char* refusal() const { return refused_.load(std::memory_order_acquire) ? setup_.refusal() : nullptr; }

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
    std::uint8_t nmt_state = 0x7F;
    int missed = 0;
    bool tpdo_seen = false;
    bool in_fault = false;
    bool first_status = true;  // the first statusword after the set-up (what state robotd found it in)
    bool reported = false;     // its heartbeat showed the NMT state we wait for
    PowerStateMachine psm;
  };
  enum class Phase : std::uint8_t { Configuring, Running, Refused };
  // After an NMT command: the state the nodes' heartbeats must show before we go on.
  enum class Await : std::uint8_t { None, PreOperational, Operational };
  void await_state(Await what, hal::timestamp_ns now) noexcept;
  void enter_running(hal::timestamp_ns now) noexcept;
  void begin_setup(hal::timestamp_ns now) noexcept;
  void latch(Counter why) noexcept;
  void configure_step(hal::timestamp_ns now) noexcept;
  void send_rpdo(const Drive& d, std::uint16_t cw, std::int32_t velocity) noexcept;
  void send_nmt(std::uint8_t command) noexcept;
  void send_heartbeat(hal::timestamp_ns now) noexcept;
  void on_heartbeat(Drive& d, const socketcan::CanFrame& f, hal::timestamp_ns now) noexcept;
  void on_emcy(const socketcan::CanFrame& f) noexcept;
  std::int32_t to_counts_per_s(double wheel_radps, int sign) const noexcept;

  WheelDriveParams p_;
  socketcan::CanSocket& bus_;
  const hal::Clock& clock_;
  Drive drives_[2];
  SdoClient sdo_left_, sdo_right_;
  DriveSetup setup_;
  Phase phase_ = Phase::Configuring;
  Await await_ = Await::None;
  hal::timestamp_ns await_until_ = 0;
  std::atomic<bool> refused_{false};
  bool fault_ = false;
  bool resetup_pending_ = false;     // a node rebooted: stop both, then set both up again
  hal::timestamp_ns resetup_at_ = 0;
  hal::timestamp_ns next_heartbeat_ = 0;
  hal::timestamp_ns fault_grace_until_ = 0;  // after a recovery: the drives' fault reset in progress
  std::uint32_t last_fault_reset_ = 0;
  bool want_enable_ = false;
  std::uint16_t emcy_code_ = 0;
  std::uint8_t emcy_register_ = 0;
  std::uint32_t sdo_abort_ = 0;
  hal::timestamp_ns retry_at_ = 0;
  std::uint32_t seq_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"sync_sent", "tpdo_missed", "faults", "emcy", "heartbeat_timeouts", "bus_off", "sdo_errors", "recoveries",
       "emcy_warnings", "node_reboots", "recoveries_refused", "found_stopped", "mode_mismatch", "wrong_device"}};
};

}  // namespace robot::drivers::canopen
