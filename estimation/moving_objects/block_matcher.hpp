#pragma once
// Dense disparity of a whole rectified pair (`robot stereo`): the sum of absolute differences over
// a square window for every disparity (box-filtered difference images), winner-take-all with a
// parabola through the best cost and its neighbours, and three validity checks -- the window must
// be textured, the best cost must beat the second best away from it by a uniqueness margin, and
// the right image's winner at the matched pixel must point back (left-right consistency).
// Output in the KITTI convention: disparity x 256 in 16 bits, 0 = invalid.
// configure() allocates the cost volume; compute() never allocates.
#include <cstdint>
#include <vector>

namespace robot::moving_objects {

struct BlockMatcherParams {
  int max_disparity_px = 64;
  int window_radius = 4;
  double uniqueness = 0.1;      // second best (more than 1 px away) must cost (1 + u) x the best
  double min_texture = 1.5;     // mean |horizontal gradient| in the window, grey levels
  int lr_tolerance_px = 1;
};

struct DisparityStats {
  int valid = 0, pixels = 0;
  double valid_fraction = 0;
};

class BlockMatcher {
 public:
  void configure(int width, int height, const BlockMatcherParams& p);
  DisparityStats compute(const std::uint8_t* left, const std::uint8_t* right, int stride, std::uint16_t* disparity_x256) noexcept;

 private:
  void box(const float* src, float* dst) noexcept;
  BlockMatcherParams p_;
  int w_ = 0, h_ = 0, D_ = 0;
  std::vector<float> cost_;  // D x (w x h)
  std::vector<float> diff_, tmp_, texture_;
  std::vector<std::int16_t> right_best_;
};

}  // namespace robot::moving_objects
