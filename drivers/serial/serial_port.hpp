#pragma once
// A serial port for devices like the Xsens MTi: raw 8N1 at a configured baud rate, exclusive
// (TIOCEXCL), non-blocking; reads wait at most a given time with poll(). A vanished device (USB
// adapter unplugged, pty closed) is reported as Unavailable and reopen() tries again later.
//
// USB serial adapters (FTDI) buffer for 16 ms by default; for a 100-400 Hz IMU set
//   echo 1 > /sys/bus/usb-serial/devices/ttyUSB0/latency_timer
// (or a udev rule) so samples are not delivered in bursts.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "drivers/hal/counters.hpp"
#include "drivers/hal/status.hpp"

namespace robot::drivers::serial {

class SerialPort {
 public:
  enum class Counter : std::uint8_t { Opens, OpenFailures, ReadErrors, WriteErrors, Disconnects, kCount };

  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  // Baud rates from 9600 to 921600; anything else is InvalidArgument.
  hal::Status open(const std::string& path, int baud) noexcept;
  hal::Status reopen() noexcept { return open(path_, baud_); }
  void close() noexcept;
  bool is_open() const { return fd_ >= 0; }

  // Reads what is available (waiting up to timeout_ms for the first byte). Ok with n > 0,
  // Timeout with n = 0, Unavailable if the device went away (the port is then closed).
  hal::Status read(std::uint8_t* buf, std::size_t cap, std::size_t& n, int timeout_ms) noexcept;
  // Writes everything or reports why not (non-blocking; a full buffer is Overflow).
  hal::Status write(const std::uint8_t* data, std::size_t n) noexcept;

  std::span<const hal::NamedCounter> counters() const noexcept { return counters_.all(); }
  const char* last_error() const { return error_; }
  static bool baud_supported(int baud);

 private:
  std::string path_;
  int baud_ = 115200;
  int fd_ = -1;
  char error_[128] = {};
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"opens", "open_failures", "read_errors", "write_errors", "disconnects"}};
};

}  // namespace robot::drivers::serial
