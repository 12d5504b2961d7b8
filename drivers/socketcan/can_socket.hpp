#pragma once
// SocketCAN transport: a CAN_RAW socket bound to an interface (or any injected descriptor that
// carries struct can_frame, such as one end of a socketpair in tests), exact-ID receive filters
// (in the kernel where it supports them, always in software too), error frames decoded into a bus
// state, non-blocking I/O with ENOBUFS/ENETDOWN handled and counted, receive times on the robot's
// monotonic clock.
#include <cstdint>
#include <span>

#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/status.hpp"

namespace robot::drivers::socketcan {

struct CanFrame {
  std::uint32_t id = 0;  // 11 or 29 bits
  bool extended = false;
  bool rtr = false;
  std::uint8_t dlc = 0;
  std::uint8_t data[8] = {};
  std::int64_t timestamp_ns = 0;  // receive time, monotonic clock
};

enum class BusState : std::uint8_t { ErrorActive, Warning, Passive, BusOff };
const char* to_string(BusState s);

class CanSocket {
 public:
  enum class Counter : std::uint8_t {
    Rx, Tx, RxFiltered, TxNoBuffers, NetDown, ErrorFrames, BusOff, Passive, Warning, Restarted, Malformed, BackToActive,
    kCount
  };

  CanSocket(const hal::Clock& clock) : clock_(clock) {}
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Opens CAN_RAW on an interface such as "can0" or "vcan0". Unavailable if it does not exist.
  hal::Status open(const char* interface) noexcept;
  // Takes ownership of a descriptor that carries struct can_frame records (tests: a socketpair).
  void adopt(int fd) noexcept;
  // A bus carried over a UNIX seqpacket socket, one struct can_frame per record (the drive twins
  // of `robot hil-twins` serve one). Unavailable if nobody listens there.
  hal::Status connect_unix(const char* path) noexcept;
  void close() noexcept;
  bool is_open() const { return fd_ >= 0; }

  // Receive only these standard IDs (empty: everything). Error frames always pass.
  hal::Status set_filters(std::span<const std::uint32_t> ids) noexcept;
  // Ask the kernel for error frames (bus-off, controller problems, restarts).
  hal::Status enable_error_frames() noexcept;

  // Next data frame: Ok, NoData, or Unavailable (interface down). Error frames are consumed here
  // and update bus_state() and the counters.
  hal::Status read(CanFrame& out) noexcept;
  // Ok, Overflow (the interface queue is full: ENOBUFS), or Unavailable (ENETDOWN).
  hal::Status write(const CanFrame& f) noexcept;

  BusState bus_state() const { return bus_; }
  std::span<const hal::NamedCounter> counters() const noexcept { return counters_.all(); }
  std::uint64_t count(Counter c) const { return counters_.get(c); }

 private:
  void on_error_frame(std::uint32_t id, const std::uint8_t* data) noexcept;
  bool accepted(std::uint32_t id) const noexcept;

  const hal::Clock& clock_;
  int fd_ = -1;
  std::uint32_t filter_[32] = {};
  std::size_t filters_ = 0;
  BusState bus_ = BusState::ErrorActive;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"rx", "tx", "rx_filtered", "tx_no_buffers", "net_down", "error_frames", "bus_off", "error_passive",
       "error_warning", "restarted", "malformed", "back_to_error_active"}};
};

}  // namespace robot::drivers::socketcan
