#pragma once
// Harris corners (Harris & Stephens 1988) on level 0 of an ImagePyramid, whose gradients are
// already computed: the structure tensor summed over a 5 x 5 window, response det - k tr^2, 3 x 3
// non-maximum suppression, a threshold relative to the strongest response, and a grid so that
// every part of the view keeps points (steering needs them spread, not piled on one facade).
// Buffers are sized in configure(); detect() allocates nothing.
#include <span>
#include <vector>

#include "estimation/path_following/image_pyramid.hpp"

namespace robot::path_following {

struct HarrisParams {
  int max_corners = 300;
  int grid_cols = 8, grid_rows = 6;
  int border_px = 12;              // no corner nearer the edge (room for the tracker's patch)
  double k = 0.04;
  double relative_threshold = 0.001;  // of the strongest response in the image
  int min_distance_px = 5;         // to a point already present (see detect's `existing`)
};

struct HarrisCorner {
  float x = 0, y = 0, response = 0;
};

class HarrisDetector {
 public:
  void configure(int width, int height, const HarrisParams& p);
  // At most `budget` (<= max_corners) corners, strongest per grid cell, none nearer than
  // min_distance_px to a point of `existing`. The span stays valid until the next call.
  std::span<const HarrisCorner> detect(const ImagePyramid& image, std::span<const HarrisCorner> existing, int budget) noexcept;
  const HarrisParams& params() const { return p_; }

 private:
  HarrisParams p_;
  int width_ = 0, height_ = 0;
  std::vector<float> sxx_, syy_, sxy_, tmp_, response_;
  std::vector<HarrisCorner> cell_best_;  // per cell, per_cell_ slots sorted by response
  std::vector<int> cell_count_;
  std::vector<std::uint8_t> occupied_;   // coarse occupancy of the existing points
  std::vector<HarrisCorner> out_;
  int per_cell_ = 1;
};

}  // namespace robot::path_following
