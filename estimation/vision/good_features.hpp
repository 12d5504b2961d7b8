#pragma once
// Shi-Tomasi "good features to track" (the smaller eigenvalue of the gradient structure tensor
// over a 5x5 window) with a spatial spread: the image is cut into a grid and each cell keeps only
// its strongest corners, so the moving robot's homography sees the whole view and a textured
// person cannot take the whole budget. A corner must exceed quality x the strongest response.
// Buffers are allocated in configure(); detect() never allocates.
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

struct CornerPoint {
  float x = 0, y = 0;
  float score = 0;  // the smaller eigenvalue (grey levels squared)
};

struct GoodFeaturesParams {
  int max_corners = 300;
  int grid_cols = 8, grid_rows = 6;
  double quality = 0.01;   // relative to the strongest response in the image
  double min_score = 6;    // absolute floor (sensor noise alone gives about 1)
  int border_px = 8;
};

class GoodFeatures {
 public:
  void configure(int width, int height, const GoodFeaturesParams& p);
  // Corners from the gradients of one image (an ImagePyramid's level 0). Valid until the next call.
  // `exclude` (optional, width x height, nonzero = skip) keeps corners off a region.
  std::span<const CornerPoint> detect(const ImageF32& gx, const ImageF32& gy, const std::uint8_t* exclude = nullptr) noexcept;
  const GoodFeaturesParams& params() const { return p_; }

 private:
  GoodFeaturesParams p_;
  int width_ = 0, height_ = 0, per_cell_ = 1;
  ImageF32 xx_, xy_, yy_, tmp_, score_;
  std::vector<CornerPoint> cell_best_;
  std::vector<std::int32_t> cell_count_;
  std::vector<CornerPoint> out_;
};

}  // namespace robot::vision
