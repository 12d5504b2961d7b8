#pragma once
// Latest-value mailbox (triple buffer) between one writer loop and one reader loop. Wait-free on
// both sides: the writer never waits for the reader, the reader always gets the newest complete
// value, and on a miss keeps the last one it had.
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace robot::hal {

template <typename T>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T>, "mailbox values are plain records");
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

 public:
  void publish(const T& v) noexcept {
    buffers_[back_] = v;
    const std::uint8_t prev = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  // Copies the newest value into out. Returns true if it is newer than the previous read;
  // false leaves out holding the last value read (or untouched if nothing was ever published).
  bool read(T& out) noexcept {
    bool fresh = false;
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = prev & kIndexMask;
      fresh = true;
      has_value_ = true;
    }
    if (has_value_) out = buffers_[front_];
    return fresh;
  }

  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  std::array<T, 3> buffers_{};
  std::uint8_t back_ = 0;                 // writer-owned
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t front_ = 2;    // reader-owned
  bool has_value_ = false;                // reader-owned
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace robot::hal
