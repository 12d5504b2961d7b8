#pragma once
// Fixed-size histogram of loop wake-up lateness at 1 us resolution up to 20 ms (beyond that the
// sample lands in an overflow bin; the exact maximum is kept separately). No allocation.
#include <array>
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::runtime {

class LatenessHistogram {
 public:
  static constexpr std::size_t kBins = 20'000;  // 1 us each

  void record(hal::duration_ns lateness) noexcept;
  void clear() noexcept;
  std::uint64_t count() const noexcept { return count_; }
  // Upper edge of the bin that holds the p-quantile (p in [0, 1]), in microseconds; 0 if empty.
  double percentile_us(double p) const noexcept;
  double max_us() const noexcept { return static_cast<double>(max_ns_) * 1e-3; }
  double mean_us() const noexcept { return count_ ? static_cast<double>(sum_ns_) * 1e-3 / static_cast<double>(count_) : 0.0; }

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  hal::duration_ns max_ns_ = 0;
  hal::duration_ns sum_ns_ = 0;
};

}  // namespace robot::runtime
