#pragma once
// Xsens Xbus framing (MT Low-Level Communication Protocol): PREAMBLE 0xFA, BID (0xFF from the
// master), MID, LEN (255 announces a 16-bit big-endian extended length), DATA, CHECKSUM; the
// checksum makes the 8-bit sum of BID .. CHECKSUM zero. The parser accepts BID 0xFF only (all the
// device sends), is byte-wise, and resynchronises
// after a bad checksum by rescanning from the byte after the false preamble, so a valid message
// hidden in garbage is never lost. No allocation after construction.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace robot::drivers::xsens {

constexpr std::uint8_t kPreamble = 0xFA;
constexpr std::uint8_t kMasterBid = 0xFF;
constexpr std::uint16_t kMaxPayload = 2048;

enum Mid : std::uint8_t {
  kReqDid = 0x00,
  kDeviceId = 0x01,
  kGoToMeasurement = 0x10,
  kGoToMeasurementAck = 0x11,
  kReqConfiguration = 0x0C,
  kConfiguration = 0x0D,
  kReqProductCode = 0x1C,
  kProductCode = 0x1D,
  kGoToConfig = 0x30,
  kGoToConfigAck = 0x31,
  kMtData = 0x32,          // legacy (MTi of the 2008 generation)
  kMtData2 = 0x36,
  kWakeUp = 0x3E,
  kWakeUpAck = 0x3F,
  kReset = 0x40,
  kError = 0x42,
  kSetPeriod = 0x04,
  kSetPeriodAck = 0x05,
  kSetOutputMode = 0xD0,
  kSetOutputModeAck = 0xD1,
  kSetOutputSettings = 0xD2,
  kSetOutputSettingsAck = 0xD3,
  kSetOutputSkipFactor = 0xD4,
  kSetOutputSkipFactorAck = 0xD5,
  kSetOutputConfiguration = 0xC0,
  kSetOutputConfigurationAck = 0xC1,
};

struct XbusMessage {
  std::uint8_t bid = 0;
  std::uint8_t mid = 0;
  std::uint16_t length = 0;
  const std::uint8_t* data = nullptr;  // valid until the next push()
};

struct XbusCounters {
  std::uint64_t messages = 0;
  std::uint64_t bad_checksums = 0;
  std::uint64_t oversize = 0;       // a length beyond kMaxPayload: treated as a false preamble
  std::uint64_t bytes_skipped = 0;  // bytes discarded while hunting for a preamble
};

class XbusParser {
 public:
  XbusParser();
  // Feeds one byte; returns true when it completes a valid message (available in `out`).
  bool push(std::uint8_t byte, XbusMessage& out) noexcept;
  const XbusCounters& counters() const { return counters_; }
  void reset() noexcept { fill_ = 0; }

 private:
  // Tries to take one message from the start of the buffer: 1 = done, 0 = need more, -1 = not a message here.
  int try_parse(XbusMessage& out) noexcept;
  void drop_front(std::size_t n) noexcept;

  std::vector<std::uint8_t> buf_;  // sized once: the largest frame
  std::size_t fill_ = 0;
  std::vector<std::uint8_t> payload_;
  XbusCounters counters_;
};

// Encodes a message into out (capacity cap); returns the frame length, 0 if it does not fit.
std::size_t xbus_encode(std::uint8_t mid, const std::uint8_t* data, std::uint16_t length, std::uint8_t* out,
                        std::size_t cap, std::uint8_t bid = kMasterBid) noexcept;

}  // namespace robot::drivers::xsens
