#pragma once
// One producer loop, several consumers: a loop that reads a device (IMU, wheels) hands each
// reading to every pipeline that subscribed, each through its own SPSC queue. Subscriptions are
// made at start-up only; a full queue loses that reading for that consumer alone (counted).
#include <array>
#include <cstddef>
#include <cstdint>

namespace robot::app {

template <typename Queue, std::size_t kMax = 4>
class FeedFanOut {
 public:
  // Start-up only. False when kMax consumers are already attached.
  bool add(Queue* q) {
    if (!q || n_ == kMax) return false;
    queues_[n_++] = q;
    return true;
  }
  template <typename T>
  void push(const T& v) noexcept {
    for (std::size_t i = 0; i < n_; ++i)
      if (!queues_[i]->try_push(v)) ++overflows_;
  }
  std::size_t size() const { return n_; }
  std::uint64_t overflows() const { return overflows_; }

 private:
  std::array<Queue*, kMax> queues_{};
  std::size_t n_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace robot::app
