#pragma once
// Result codes of every device and real-time call: no exceptions on real-time paths.
#include <cstdint>

namespace robot::hal {

enum class Status : std::uint8_t {
  Ok,
  NoData,           // nothing new since the last read; not an error
  Timeout,          // the device missed a deadline it promised
  Fault,            // the device reports or is in a fault state
  InvalidArgument,  // the caller passed something the device cannot take
  NotConfigured,    // lifecycle violated: configure/activate first
  Unavailable,      // the device (or its library) is not present
  Overflow,         // data was dropped because a buffer was full
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NoData: return "no_data";
    case Status::Timeout: return "timeout";
    case Status::Fault: return "fault";
    case Status::InvalidArgument: return "invalid_argument";
    case Status::NotConfigured: return "not_configured";
    case Status::Unavailable: return "unavailable";
    case Status::Overflow: return "overflow";
  }
  return "unknown";
}

constexpr bool ok(Status s) { return s == Status::Ok; }

}  // namespace robot::hal
