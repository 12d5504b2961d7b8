#pragma once
// Nearest-neighbour matching of float descriptors (SIFT) by brute force: Lowe's ratio test on the
// two nearest neighbours, then a mutual check (the match must also be the query's nearest seen from
// the other side). Buffers are sized in configure(); match() allocates nothing.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/vision/sift_detector.hpp"

namespace robot::vision {

struct DescriptorMatch {
  std::uint16_t a = 0, b = 0;  // indices into the two feature sets
  float distance = 0;          // L2
  float ratio = 0;             // nearest / second nearest
};

class DescriptorMatcher {
 public:
  void configure(std::size_t max_features, double ratio = 0.6, bool mutual = true);
  std::span<const DescriptorMatch> match(std::span<const SiftFeature> a, std::span<const SiftFeature> b) noexcept;
  std::size_t ratio_rejected() const { return ratio_rejected_; }
  std::size_t mutual_rejected() const { return mutual_rejected_; }

 private:
  float ratio2_ = 0.36F;
  bool mutual_ = true;
  std::vector<std::int32_t> best_for_b_;  // per b: nearest a
  std::vector<float> best_d2_for_b_;
  std::vector<DescriptorMatch> matches_;
  std::size_t ratio_rejected_ = 0, mutual_rejected_ = 0;
};

// Squared L2 distance of two 128-float descriptors.
float descriptor_distance2(const std::array<float, 128>& x, const std::array<float, 128>& y) noexcept;

}  // namespace robot::vision
