#pragma once
// Fixed-capacity record of the run for the report and plot: allocated and touched at start-up,
// then a ring that keeps the newest samples if the run outlasts it (counted, never reallocated).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "drivers/hal/time.hpp"

namespace robot::app {

struct TrajectorySample {
  std::int64_t timestamp_ns = 0;  // robot monotonic clock, ns
  double true_x_m = 0, true_y_m = 0, true_yaw_rad = 0;
  double odom_x_m = 0, odom_y_m = 0, odom_yaw_rad = 0;
  double commanded_linear_mps = 0, commanded_angular_radps = 0;
  double true_linear_mps = 0;
  bool has_truth = false;
};

class TrajectoryLog {
 public:
  explicit TrajectoryLog(std::size_t capacity) : samples_(capacity) {}
  void push(const TrajectorySample& s) noexcept {
    if (samples_.empty()) return;
    samples_[next_ % samples_.size()] = s;
    ++next_;
  }
  std::size_t size() const { return next_ < samples_.size() ? next_ : samples_.size(); }
  std::uint64_t overwritten() const { return next_ > samples_.size() ? next_ - samples_.size() : 0; }
  // i-th oldest sample still held.
  const TrajectorySample& at(std::size_t i) const {
    const std::size_t first = next_ > samples_.size() ? next_ % samples_.size() : 0;
    return samples_[(first + i) % samples_.size()];
  }

 private:
  std::vector<TrajectorySample> samples_;
  std::uint64_t next_ = 0;
};

}  // namespace robot::app
