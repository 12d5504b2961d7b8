#pragma once
// A byte-level twin of an Xsens MTi behind a pseudo-terminal, of one named generation (see
// mti_generation.hpp): it answers every message its generation's Xbus documentation lists (the
// request form of a setting with its current value, a set form with an ack, error 0x04 for what
// that generation does not know or outside the state it is valid in), streams what its output
// configuration says from the IMU samples it is given, and models power-up: after booting it
// sends WakeUp and, unless WakeUpAck comes within the wake-up window, goes to measurement with
// its stored configuration (Reset does the same). The configuration is non-volatile: it survives
// power cycles and replugs. Its clock is a crystal off by clock_error_ppm: samples are taken on
// that clock's ticks, and SampleTimeFine is its uptime in 10 kHz ticks, wrapping at 2^32. It can
// inject garbage, checksum errors, pauses and an unplug/replug (a new pty behind the same symlink,
// as a USB adapter re-enumerating would give). Stepped by the simulator; no threads.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/time.hpp"
#include "hal_sim/twins/mti_generation.hpp"
#include "hal_sim/twins/mti_legacy_output.hpp"
#include "hal_sim/twins/mti_output_configuration.hpp"
#include "hal_sim/twins/mti_settings.hpp"

namespace robot::sim {

struct MtiTwinOptions {
  MtiGeneration generation = MtiGeneration::Mti300;
  std::uint32_t device_id = 0;  // 0: the generation's example (MTi-300 0x037003F8, MTi 0x00300A5C)
  double boot_s = 0.6;          // power-up to WakeUp (a real MTi takes 0.5-1 s)
  double wakeup_window_s = 0.1; // how long it waits for WakeUpAck before it starts measuring
  // false: the device has been powered since before the first step() and is measuring with its
  // stored configuration (nobody heard its WakeUp); true: it powers up at the first step().
  bool power_up_at_first_step = false;
};

class MtiTwin {
 public:
  // Creates the pty and a symlink to it at link_path (what the driver opens).
  explicit MtiTwin(std::string link_path, MtiTwinOptions o = {});
  ~MtiTwin();
  MtiTwin(const MtiTwin&) = delete;
  MtiTwin& operator=(const MtiTwin&) = delete;

  bool ok() const { return master_ >= 0; }
  const std::string& path() const { return link_; }

  // Handles what the driver sent and, in measurement, sends the samples due by `now` (the device
  // takes each on its own clock; the motion is the latest `sample`, in REP-103).
  void step(hal::timestamp_ns now, const hal::ImuSample& sample);

  // Fault injection.
  void inject_garbage(std::size_t bytes, std::uint64_t seed);
  void corrupt_next_checksum() { corrupt_next_ = true; }
  void pause_until(hal::timestamp_ns t) { paused_until_ = t; }
  void unplug();   // closes the pty: the driver sees the device vanish
  void replug();   // a new pty behind the same path; the (USB-powered) device powers up again
  // Power cycle at `now` on the same line (an RS-232 MTi with its own supply): deaf and silent
  // for boot_s, then WakeUp and, unacknowledged, measurement with the stored configuration: the
  // driver may see data again without ever having timed out, its SampleTimeFine gone back.
  void power_cycle(hal::timestamp_ns now, double boot_s = 0.6);
  void set_clock_error_ppm(double ppm) { clock_error_ppm_ = ppm; }
  // The SampleTimeFine of a sample taken at `now`.
  std::uint32_t sample_time_fine(hal::timestamp_ns now) const { return static_cast<std::uint32_t>(ticks(now, 10'000)); }
  // Keep every streamed sample's truth, in order (tests compare the driver's output with it).
  void record_sent(bool on) { record_ = on; }
  const std::vector<hal::ImuSample>& sent() const { return sent_; }

  MtiGeneration generation() const { return o_.generation; }
  bool legacy() const { return o_.generation == MtiGeneration::Legacy2008; }
  bool booting() const { return state_ == State::Booting; }
  bool measuring() const { return state_ == State::Measurement; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t data_frames_sent() const { return data_frames_; }
  std::uint64_t wakeups_sent() const { return wakeups_; }
  std::uint64_t wakeups_acked() const { return wakeups_acked_; }
  std::uint64_t errors_sent() const { return errors_; }
  int configured_rate_hz() const;  // the packet rate its configuration gives
  const MtiOutputConfiguration& output_configuration() const { return output_; }
  const MtiLegacyOutput& legacy_output() const { return legacy_; }
  const MtiSettings& settings() const { return settings_; }

 private:
  enum class State : std::uint8_t { Booting, WakeUpWindow, Config, Measurement };
  bool open_pty();
  void power_up(hal::timestamp_ns now, double boot_s);
  std::uint64_t ticks(hal::timestamp_ns now, int per_s) const;
  void send(std::uint8_t mid, const std::vector<std::uint8_t>& data);
  void reply(const MtiReply& r);
  void read_line();
  void handle(std::uint8_t mid, const std::uint8_t* data, std::size_t len, hal::timestamp_ns now);
  bool handle_common(std::uint8_t mid, const std::uint8_t* data, std::size_t len, hal::timestamp_ns now);
  bool handle_mti300(std::uint8_t mid, const std::uint8_t* data, std::size_t len);
  bool handle_legacy(std::uint8_t mid, const std::uint8_t* data, std::size_t len);
  std::vector<std::uint8_t> configuration() const;  // the Configuration message (0x0D)
  void start_measurement(hal::timestamp_ns now);
  void stream(hal::timestamp_ns now, const hal::ImuSample& s);
  void send_data(std::uint64_t tick, const hal::ImuSample& s, bool everything);

  MtiTwinOptions o_;
  std::string link_;
  int master_ = -1;
  std::vector<std::uint8_t> rx_;
  State state_ = State::Measurement;
  hal::timestamp_ns powered_at_ = 0, state_until_ = 0, paused_until_ = 0;
  bool power_up_pending_ = true, first_step_ = true;
  std::uint64_t next_tick_ = 0;  // device tick of the next packet
  std::uint16_t counter_ = 0;
  MtiOutputConfiguration output_;
  MtiLegacyOutput legacy_;
  MtiSettings settings_;
  bool corrupt_next_ = false, record_ = false;
  std::vector<hal::ImuSample> sent_;
  const hal::ImuSample* current_ = nullptr;
  std::uint64_t frames_sent_ = 0, data_frames_ = 0, wakeups_ = 0, wakeups_acked_ = 0, errors_ = 0;
  double clock_error_ppm_ = -20.0;  // slow: the offset has to creep, the harder case for the driver
};

}  // namespace robot::sim
