#pragma once
// CRC-32 (IEEE 802.3, the zlib/MCAP polynomial), incremental.
#include <cstddef>
#include <cstdint>

namespace robot::recording {

class Crc32 {
 public:
  void update(const void* data, std::size_t n) noexcept;
  std::uint32_t value() const noexcept { return crc_ ^ 0xFFFFFFFFu; }
  void reset() noexcept { crc_ = 0xFFFFFFFFu; }
  static std::uint32_t of(const void* data, std::size_t n) noexcept {
    Crc32 c;
    c.update(data, n);
    return c.value();
  }

 private:
  std::uint32_t crc_ = 0xFFFFFFFFu;
};

}  // namespace robot::recording
