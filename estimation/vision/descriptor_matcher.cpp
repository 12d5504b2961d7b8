#include "estimation/vision/descriptor_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robot::vision {

float descriptor_distance2(const std::array<float, 128>& x, const std::array<float, 128>& y) noexcept {
  // Eight partial sums so that the compiler can keep them in vector lanes.
  float acc[8] = {};
  for (std::size_t i = 0; i < 128; i += 8)
    for (std::size_t j = 0; j < 8; ++j) {
      const float d = x[i + j] - y[i + j];
      acc[j] += d * d;
    }
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

void DescriptorMatcher::configure(std::size_t max_features, double ratio, bool mutual) {
  ratio2_ = static_cast<float>(ratio * ratio);
  mutual_ = mutual;
  best_for_b_.assign(max_features, -1);
  best_d2_for_b_.assign(max_features, 0.0F);
  matches_.assign(max_features, {});
}

std::span<const DescriptorMatch> DescriptorMatcher::match(std::span<const SiftFeature> a, std::span<const SiftFeature> b) noexcept {
  ratio_rejected_ = mutual_rejected_ = 0;
  const std::size_t na = std::min(a.size(), matches_.size()), nb = std::min(b.size(), best_for_b_.size());
  for (std::size_t j = 0; j < nb; ++j) {
    best_for_b_[j] = -1;
    best_d2_for_b_[j] = std::numeric_limits<float>::max();
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < na; ++i) {
    float d1 = std::numeric_limits<float>::max(), d2 = d1;
    std::size_t best = 0;
    for (std::size_t j = 0; j < nb; ++j) {
      const float d = descriptor_distance2(a[i].descriptor, b[j].descriptor);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = j;
      } else if (d < d2) {
        d2 = d;
      }
      if (d < best_d2_for_b_[j]) {
        best_d2_for_b_[j] = d;
        best_for_b_[j] = static_cast<std::int32_t>(i);
      }
    }
    if (nb < 2 || !(d1 < ratio2_ * d2)) {  // squared distances: d1 / d2 < ratio^2
      if (nb > 0) ++ratio_rejected_;
      continue;
    }
    matches_[n++] = {static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(best), std::sqrt(d1), std::sqrt(d1 / d2)};
  }
  if (!mutual_) return {matches_.data(), n};
  std::size_t kept = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (best_for_b_[matches_[k].b] == static_cast<std::int32_t>(matches_[k].a)) {
      matches_[kept++] = matches_[k];
    } else {
      ++mutual_rejected_;
    }
  }
  return {matches_.data(), kept};
}

}  // namespace robot::vision
