#pragma once
// Header stamps against log times, per topic. robotd logs each message at its stamp; other recorders
// log at receive time, a clock that may be offset from the stamps' but keeps pace with them. So
// stamp - log time stays within kSlackS of the topic's median offset, and a message outside that is
// corrupt: a flipped stamp byte that a writer without CRCs could not catch. (The log times
// themselves are cross-checked by McapReader against chunk ranges, indexes and statistics.)
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace robot::recording {

class StampConsistency {
 public:
  static constexpr double kSlackS = 1.0;
  void add(std::int64_t stamp_ns, std::uint64_t log_time_ns) {
    offsets_s_.push_back(static_cast<double>(stamp_ns) * 1e-9 - static_cast<double>(log_time_ns) * 1e-9);
    stamps_.push_back(stamp_ns);
    log_times_.push_back(log_time_ns);
  }
  std::size_t size() const { return offsets_s_.size(); }
  double median_offset_s() const {
    if (offsets_s_.empty()) return 0.0;
    std::vector<double> v = offsets_s_;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  // Indices of the messages (in the order added) whose stamps are implausible.
  std::vector<std::size_t> outliers() const {
    std::vector<std::size_t> out;
    const double m = median_offset_s();
    for (std::size_t i = 0; i < offsets_s_.size(); ++i)
      if (!(std::fabs(offsets_s_[i] - m) <= kSlackS)) out.push_back(i);
    return out;
  }
  std::int64_t stamp(std::size_t i) const { return stamps_[i]; }
  std::uint64_t log_time(std::size_t i) const { return log_times_[i]; }

 private:
  std::vector<double> offsets_s_;
  std::vector<std::int64_t> stamps_;
  std::vector<std::uint64_t> log_times_;
};

}  // namespace robot::recording
