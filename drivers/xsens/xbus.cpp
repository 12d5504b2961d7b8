#include "drivers/xsens/xbus.hpp"

#include <cstring>

namespace robot::drivers::xsens {

namespace {
constexpr std::size_t kMaxFrame = 1 + 1 + 1 + 1 + 2 + kMaxPayload + 1;
}

XbusParser::XbusParser() : buf_(kMaxFrame), payload_(kMaxPayload) {}

void XbusParser::drop_front(std::size_t n) noexcept {
  std::memmove(buf_.data(), buf_.data() + n, fill_ - n);
  fill_ -= n;
}

int XbusParser::try_parse(XbusMessage& out) noexcept {
  if (fill_ < 1) return 0;
  if (buf_[0] != kPreamble) return -1;
  // Everything the device sends carries the master's bus id: a preamble followed by anything else
  // is garbage, rejected at once rather than after waiting for a length's worth of bytes.
  if (fill_ >= 2 && buf_[1] != kMasterBid) return -1;
  if (fill_ < 4) return 0;
  std::size_t header = 4;
  std::size_t len = buf_[3];
  if (len == 0xFF) {
    if (fill_ < 6) return 0;
    len = (static_cast<std::size_t>(buf_[4]) << 8) | buf_[5];
    header = 6;
  }
  if (len > kMaxPayload) {
    ++counters_.oversize;
    return -1;
  }
  const std::size_t total = header + len + 1;
  if (fill_ < total) return 0;
  std::uint8_t sum = 0;
  for (std::size_t i = 1; i < total; ++i) sum = static_cast<std::uint8_t>(sum + buf_[i]);
  if (sum != 0) {
    ++counters_.bad_checksums;
    return -1;
  }
  std::memcpy(payload_.data(), buf_.data() + header, len);
  out.bid = buf_[1];
  out.mid = buf_[2];
  out.length = static_cast<std::uint16_t>(len);
  out.data = payload_.data();
  drop_front(total);
  ++counters_.messages;
  return 1;
}

bool XbusParser::push(std::uint8_t byte, XbusMessage& out) noexcept {
  if (fill_ == buf_.size()) {  // cannot happen with a bounded length; drop the oldest byte to stay safe
    drop_front(1);
    ++counters_.bytes_skipped;
  }
  buf_[fill_++] = byte;
  for (;;) {
    const int r = try_parse(out);
    if (r == 1) return true;
    if (r == 0) return false;
    // Not a message at the front: drop one byte and look for the next preamble in what we have.
    std::size_t skip = 1;
    while (skip < fill_ && buf_[skip] != kPreamble) ++skip;
    counters_.bytes_skipped += skip;
    drop_front(skip);
  }
}

std::size_t xbus_encode(std::uint8_t mid, const std::uint8_t* data, std::uint16_t length, std::uint8_t* out,
                        std::size_t cap, std::uint8_t bid) noexcept {
  const bool ext = length >= 0xFF;
  const std::size_t total = (ext ? 6u : 4u) + length + 1u;
  if (total > cap || length > kMaxPayload) return 0;
  std::size_t i = 0;
  out[i++] = kPreamble;
  out[i++] = bid;
  out[i++] = mid;
  if (ext) {
    out[i++] = 0xFF;
    out[i++] = static_cast<std::uint8_t>(length >> 8);
    out[i++] = static_cast<std::uint8_t>(length & 0xFF);
  } else {
    out[i++] = static_cast<std::uint8_t>(length);
  }
  if (length) std::memcpy(out + i, data, length);
  i += length;
  std::uint8_t sum = 0;
  for (std::size_t k = 1; k < i; ++k) sum = static_cast<std::uint8_t>(sum + out[k]);
  out[i++] = static_cast<std::uint8_t>(0x100 - sum);
  return i;
}

}  // namespace robot::drivers::xsens
