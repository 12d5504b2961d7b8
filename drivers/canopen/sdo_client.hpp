#pragma once
// Expedited SDO client (CiA 301): one request at a time to one node, non-blocking. Writes of 1-4
// bytes (download) and reads of up to 4 bytes (upload), with the server's abort codes reported
// and a timeout. Segmented transfers are not needed for drive set-up and are refused.
#include <cstdint>

#include "drivers/hal/status.hpp"
#include "drivers/hal/time.hpp"
#include "drivers/socketcan/can_socket.hpp"

namespace robot::drivers::canopen {

class SdoClient {
 public:
  enum class State : std::uint8_t { Idle, Waiting, Done, Aborted, TimedOut, Failed };

  SdoClient(socketcan::CanSocket& bus, std::uint8_t node, double timeout_s = 0.1)
      : bus_(bus), node_(node), timeout_ns_(hal::from_seconds(timeout_s)) {}

  hal::Status write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size, hal::timestamp_ns now) noexcept;
  hal::Status read(std::uint16_t index, std::uint8_t sub, hal::timestamp_ns now) noexcept;
  // Offer every received frame; returns true if it was this client's response.
  bool on_frame(const socketcan::CanFrame& f) noexcept;
  // Times out a request that got no answer.
  void poll(hal::timestamp_ns now) noexcept;

  State state() const { return state_; }
  void reset() noexcept { state_ = State::Idle; }
  bool busy() const { return state_ == State::Waiting; }
  std::uint32_t value() const { return value_; }      // after a read
  std::uint32_t abort_code() const { return abort_; }  // after an abort, e.g. 0x06020000: object does not exist

 private:
  hal::Status send(const std::uint8_t data[8], hal::timestamp_ns now) noexcept;
  socketcan::CanSocket& bus_;
  std::uint8_t node_;
  hal::duration_ns timeout_ns_;
  State state_ = State::Idle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool reading_ = false;
  hal::timestamp_ns sent_at_ = 0;
  std::uint32_t value_ = 0, abort_ = 0;
};

const char* sdo_abort_text(std::uint32_t code);

}  // namespace robot::drivers::canopen
