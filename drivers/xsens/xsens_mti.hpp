#pragma once
// The Xsens MTi driver: a non-blocking state machine over a serial port.
//   open -> GoToConfig (acked, retried) -> ReqDID -> ReqProductCode -> SetOutputConfiguration
//   (MTData2: packet counter, sample time fine, quaternion, rate of turn, acceleration at the
//   configured rates, number format and coordinate system; the ack must list exactly that) ->
//   GoToMeasurement -> stream
// The legacy protocol (MTData, 2008 generation) is configured with SetPeriod /
// SetOutputSkipFactor / SetOutputMode / SetOutputSettings instead, read back with
// ReqConfiguration, and has no SampleTimeFine: its samples are stamped on arrival.
// A device found streaming at open is sent to config first (its packets are ignored until the
// driver's own configuration is measuring); a WakeUp (the device powered up or reset) is
// acknowledged at once, which keeps the device in config, and the set-up starts over. Silence in
// measurement, a closed port, a refused configuration or too many failures fall back to
// reopening and reconfiguring, counted; robotd keeps running meanwhile (read() reports NoData).
// Samples are converted to REP-103 in imu_link whatever frame the device outputs (ENU, NED, NWU)
// and stamped on the robot's monotonic clock, strictly increasing; the SampleTimeFine conversion
// starts over on every (re)configuration and whenever the device clock contradicts it (a reboot
// seen without a timeout or a WakeUp), counted in time_resets.
#include <cstdint>
#include <span>
#include <string>

#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "drivers/serial/serial_port.hpp"
#include "drivers/xsens/legacy_configuration.hpp"
#include "drivers/xsens/mtdata2.hpp"
#include "drivers/xsens/output_configuration.hpp"
#include "drivers/xsens/sample_time.hpp"
#include "drivers/xsens/xbus.hpp"

namespace robot::drivers::xsens {

struct MtiParams {
  enum class Protocol : std::uint8_t { MtData2, LegacyMtData };
  Protocol protocol = Protocol::MtData2;  // LegacyMtData: MTi of the 2008 generation
  std::string port = "/dev/ttyUSB0";
  int baud = 921600;
  int rate_hz = 100;              // MTData2: a divisor of 400 Hz; legacy: 1..400 Hz
  int orientation_rate_hz = 0;    // MTData2: 0 = rate_hz; lower: packets in between carry no quaternion
  NumberFormat number_format = NumberFormat::Float32;    // legacy: not Float64
  CoordinateSystem coordinates = CoordinateSystem::Enu;  // legacy: Nwu (its default) or Ned
  double reply_timeout_s = 0.5;   // per configuration request
  int retries = 3;                // per request, before the driver starts over
  double data_timeout_s = 0.2;    // silence in measurement mode that counts as a lost device
  double reopen_interval_s = 1.0;
  std::uint16_t device_id = 40;
};

class XsensMti final : public hal::DeviceBase<hal::ImuDevice> {
 public:
  enum class State : std::uint8_t {
    Closed, GoToConfig, ReqDid, ReqProductCode, SetOutput, SetPeriod, SetSkipFactor, SetOutputMode, SetOutputSettings,
    ReqConfiguration, GoToMeasurement, Measuring
  };
  enum class Counter : std::uint8_t {
    Samples, ChecksumErrors, DroppedPackets, Timeouts, Restarts, Disconnects, DecodeErrors, DeviceErrors,
    QueueOverflows,
    TimeResets,     // the SampleTimeFine conversion lost its lock: (re)configuration, or a jump below
    TimeJumps,      // ... of which found in the data: device clock went back (reboot) or stamp too old
    TimeStepsBack,  // a stamp that would have gone back (offset corrected down), emitted 1 ns later instead
    ConfigMismatches,  // the device acked or reported a configuration other than the one sent
    WakeUps,           // WakeUp messages (device power-up or reset), each acknowledged
    PartialPackets,    // data without rate of turn or acceleration (not a sample; not an error)
    kCount
  };

  XsensMti(const MtiParams& p, const hal::Clock& clock);
  const char* name() const noexcept override { return "xsens_mti"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  // Oldest queued sample; NoData when none. Call poll() regularly (the IMU loop does).
  hal::Status read(hal::ImuSample& out) noexcept override;

  // Runs the state machine: reads what the port has, answers, times out. Never blocks.
  void poll() noexcept;
  State machine_state() const { return state_; }
  std::uint32_t device_serial() const { return device_serial_; }
  const char* product_code() const { return product_; }

 private:
  void on_activate() noexcept override;
  void on_deactivate() noexcept override;
  void send(std::uint8_t mid, const std::uint8_t* data = nullptr, std::uint16_t len = 0) noexcept;
  void send16(std::uint8_t mid, std::uint16_t v) noexcept;
  void enter(State s) noexcept;
  void request_for(State s) noexcept;
  void handle(const XbusMessage& m) noexcept;
  void on_data(const XbusMessage& m) noexcept;
  void restart() noexcept;
  void restart_time() noexcept;
  void failed_attempt() noexcept;

  MtiParams p_;
  const hal::Clock& clock_;
  serial::SerialPort port_;
  XbusParser parser_;
  SampleTimeConverter time_;
  hal::SpscQueue<hal::ImuSample, 256> queue_;
  State state_ = State::Closed;
  hal::timestamp_ns state_since_ = 0, last_data_ = 0, next_open_ = 0;
  int attempts_ = 0;
  bool have_counter_ = false;
  std::uint16_t last_counter_ = 0;
  std::uint32_t seq_ = 0;
  hal::timestamp_ns last_stamp_ = 0;
  std::uint32_t device_serial_ = 0;
  char product_[24] = {};
  std::uint64_t checksum_seen_ = 0;
  OutputRequest output_request_{};
  LegacyConfiguration legacy_{};
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"samples", "checksum_errors", "dropped_packets", "timeouts", "restarts", "disconnects", "decode_errors",
       "device_errors", "queue_overflows", "time_resets", "time_jumps", "time_steps_back", "config_mismatches",
       "wakeups", "partial_packets"}};
};

}  // namespace robot::drivers::xsens
