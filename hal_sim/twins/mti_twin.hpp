#pragma once
// A byte-level twin of an Xsens MTi behind a pseudo-terminal: it answers the configuration
// messages, streams MTData2 at the configured rate from the IMU samples it is given, and can
// inject garbage, checksum errors, pauses and an unplug/replug (a new pty behind the same
// symlink path, as a USB adapter re-enumerating would give) or a power cycle. Its SampleTimeFine is
// its own uptime, as on the device: 10 kHz ticks of its crystal since power-up (the first step(),
// a replug or a power cycle), wrapping at 2^32, with the crystal off by clock_error_ppm (a real
// one is off by tens of ppm). Stepped by the simulator; no threads.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/time.hpp"

namespace robot::sim {

class MtiTwin {
 public:
  // Creates the pty and a symlink to it at link_path (what the driver opens).
  explicit MtiTwin(std::string link_path, std::uint32_t device_serial = 0x037003F8);
  ~MtiTwin();
  MtiTwin(const MtiTwin&) = delete;
  MtiTwin& operator=(const MtiTwin&) = delete;

  bool ok() const { return master_ >= 0; }
  const std::string& path() const { return link_; }

  // Handles what the driver sent and, in measurement mode, sends the sample (rate-limited by the
  // configuration the driver set). Call at the IMU rate or faster.
  void step(hal::timestamp_ns now, const hal::ImuSample& sample);

  // Fault injection.
  void inject_garbage(std::size_t bytes, std::uint64_t seed);
  void corrupt_next_checksum() { corrupt_next_ = true; }
  void pause_until(hal::timestamp_ns t) { paused_until_ = t; }
  void unplug();   // closes the pty: the driver sees the device vanish
  void replug();   // a new pty behind the same path, back in config mode, uptime and counter from 0
  // Power cycle at `now` on the same line (an RS-232 MTi with its own supply): uptime and packet
  // counter restart from 0, the device is deaf and silent for boot_s (a real MTi takes 0.5-1 s),
  // then sends WakeUp and, unacknowledged, goes to measurement by itself with its stored
  // configuration (rate, protocol), as an MTi does at power-up: the driver may see data again
  // without ever having timed out, its SampleTimeFine gone back.
  void power_cycle(hal::timestamp_ns now, double boot_s = 0.6);
  bool booting() const { return booting_; }
  void set_clock_error_ppm(double ppm) { clock_error_ppm_ = ppm; }
  // The SampleTimeFine the device would put in a sample taken at `now`.
  std::uint32_t sample_time_fine(hal::timestamp_ns now) const;

  bool measuring() const { return measuring_; }
  bool legacy() const { return legacy_; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  int configured_rate_hz() const { return rate_hz_; }

 private:
  bool open_pty();
  void send(std::uint8_t mid, const std::vector<std::uint8_t>& data);
  void handle(std::uint8_t mid, const std::uint8_t* data, std::size_t len);

  std::string link_;
  int master_ = -1;
  std::vector<std::uint8_t> rx_;
  std::uint32_t serial_;
  bool measuring_ = false;
  int rate_hz_ = 100;
  hal::timestamp_ns next_sample_ = 0, paused_until_ = 0;
  std::uint16_t counter_ = 0;
  std::uint64_t frames_sent_ = 0;
  bool corrupt_next_ = false;
  bool legacy_ = false;  // configured with SetOutputMode/Settings: streams legacy MTData
  bool power_up_pending_ = true;  // the next step() is the power-up instant
  hal::timestamp_ns powered_at_ = 0, boot_done_ = 0;
  bool booting_ = false;
  double clock_error_ppm_ = -20.0;  // slow: the offset has to creep, the harder case for the driver
};

}  // namespace robot::sim
