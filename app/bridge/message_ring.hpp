#pragma once
// A bounded single-producer/single-consumer ring of variable-length messages (an encoded message
// and its channel, sequence and time), stored in one buffer allocated at construction. The
// producer never waits: a message that does not fit is refused and counted, so a consumer that
// stops reading costs the producer one failed size check per message, never a stall.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

namespace robot::bridge {

struct RingMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  const std::uint8_t* data = nullptr;  // valid until pop()
  std::size_t size = 0;
};

class MessageRing {
 public:
  // capacity_bytes is rounded up to a multiple of 8; a message larger than a quarter of it is
  // always refused (it could starve every other message).
  explicit MessageRing(std::size_t capacity_bytes)
      : capacity_((capacity_bytes + 7) & ~std::size_t{7}), buf_(new std::uint8_t[capacity_]) {}

  // Producer.
  bool try_push(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns, const std::uint8_t* data,
                std::size_t size) noexcept {
    const std::size_t need = kHeader + ((size + 7) & ~std::size_t{7});
    if (need > capacity_ / 4) return refuse();
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    std::size_t at = static_cast<std::size_t>(head % capacity_);
    std::size_t skip = 0;
    if (at + need > capacity_) skip = capacity_ - at;  // does not fit before the end: wrap
    if (head + skip + need - tail_.load(std::memory_order_acquire) > capacity_) return refuse();
    if (skip) {
      if (skip >= kHeader) put_header(at, kWrap, 0, 0, 0);
      at = 0;
    }
    put_header(at, static_cast<std::uint32_t>(size), channel, sequence, log_time_ns);
    if (size) std::memcpy(buf_.get() + at + kHeader, data, size);
    head_.store(head + skip + need, std::memory_order_release);
    pushed_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  // Consumer: the oldest message, valid until pop().
  bool peek(RingMessage& m) noexcept {
    std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    std::size_t at = static_cast<std::size_t>(tail % capacity_);
    if (capacity_ - at < kHeader || header_size(at) == kWrap) {
      tail += capacity_ - at;  // the producer wrapped here
      tail_.store(tail, std::memory_order_release);
      if (tail == head) return false;
      at = 0;
    }
    std::uint32_t size;
    std::memcpy(&size, buf_.get() + at, 4);
    std::memcpy(&m.channel, buf_.get() + at + 4, 2);
    std::memcpy(&m.sequence, buf_.get() + at + 8, 4);
    std::memcpy(&m.log_time_ns, buf_.get() + at + 12, 8);
    m.data = buf_.get() + at + kHeader;
    m.size = size;
    peeked_ = kHeader + ((size + 7) & ~std::size_t{7});
    return true;
  }
  void pop() noexcept {
    tail_.store(tail_.load(std::memory_order_relaxed) + peeked_, std::memory_order_release);
    peeked_ = 0;
  }

  std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_relaxed); }
  std::uint64_t refused() const noexcept { return refused_.load(std::memory_order_relaxed); }
  std::size_t capacity_bytes() const noexcept { return capacity_; }
  std::size_t used_bytes() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }

 private:
  static constexpr std::size_t kHeader = 24;  // size u32, channel u16, pad u16, sequence u32, time u64, pad u32
  static constexpr std::uint32_t kWrap = 0xffffffffu;

  bool refuse() noexcept {
    refused_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::uint32_t header_size(std::size_t at) const noexcept {
    std::uint32_t s;
    std::memcpy(&s, buf_.get() + at, 4);
    return s;
  }
  void put_header(std::size_t at, std::uint32_t size, std::uint16_t channel, std::uint32_t seq, std::uint64_t t) noexcept {
    std::uint8_t* p = buf_.get() + at;
    std::memcpy(p, &size, 4);
    std::memcpy(p + 4, &channel, 2);
    std::memcpy(p + 8, &seq, 4);
    std::memcpy(p + 12, &t, 8);
  }

  const std::size_t capacity_;
  std::unique_ptr<std::uint8_t[]> buf_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::size_t peeked_ = 0;  // consumer only
  alignas(64) std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace robot::bridge
