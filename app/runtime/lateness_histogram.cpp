#include "app/runtime/lateness_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace robot::runtime {

void LatenessHistogram::record(hal::duration_ns lateness) noexcept {
  if (lateness < 0) lateness = 0;  // an early wake-up counts as on time
  const auto bin = static_cast<std::size_t>(std::min<hal::duration_ns>(lateness / hal::kNsPerUs, kBins));
  ++bins_[bin];
  ++count_;
  sum_ns_ += lateness;
  max_ns_ = std::max(max_ns_, lateness);
}

void LatenessHistogram::clear() noexcept {
  bins_.fill(0);
  count_ = 0;
  max_ns_ = 0;
  sum_ns_ = 0;
}

double LatenessHistogram::percentile_us(double p) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i <= kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      if (i == kBins) return max_us();
      // A sample in bin i lies in [i, i+1) us; the bin of exact zeros reports 0.
      return (i == 0 && max_ns_ == 0) ? 0.0 : std::min(static_cast<double>(i + 1), max_us());
    }
  }
  return max_us();
}

}  // namespace robot::runtime
