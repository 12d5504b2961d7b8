#pragma once
// The camera's own motion between successive frames as an image homography: good features to
// track in the previous frame (off the tracked target, whose corners move on their own), pyramidal
// LK into the current frame with the forward-backward check, and the robust fit.
// configure() allocates; step() never allocates.
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/moving_objects/appearance_histogram.hpp"
#include "estimation/moving_objects/robust_motion_estimator.hpp"
#include "estimation/vision/good_features.hpp"
#include "estimation/vision/image_pyramid.hpp"
#include "estimation/vision/pyramidal_lk.hpp"

namespace robot::moving_objects {

struct EgoMotionParams {
  vision::GoodFeaturesParams corners;
  vision::LkParams lk;
  RobustMotionParams motion;
  int pyramid_levels = 3;
};

class EgoMotion {
 public:
  void configure(int width, int height, const EgoMotionParams& p);
  void reset();
  // The current frame. With a previous one, returns the homography previous -> current; corners
  // of the previous frame inside `exclude` (when given) are left out.
  const MotionEstimate& step(const std::uint8_t* img, int stride, const ImageWindow* exclude = nullptr) noexcept;
  bool has_previous() const { return frames_ > 1; }
  const MotionEstimate& estimate() const { return est_; }
  // The correspondences of the last step (tracked pairs) and which were inliers.
  std::span<const vision::Point2f> from() const { return {from_.data(), pairs_}; }
  std::span<const vision::Point2f> to() const { return {to_.data(), pairs_}; }
  std::span<const std::uint8_t> inliers() const { return {inlier_.data(), pairs_}; }
  int corners() const { return corners_; }
  const vision::ImagePyramid& current() const { return pyr_[cur_]; }

 private:
  EgoMotionParams p_;
  vision::ImagePyramid pyr_[2];
  int cur_ = 0;
  std::uint64_t frames_ = 0;
  vision::GoodFeatures gft_;
  vision::PyramidalLk lk_;
  RobustMotionEstimator robust_;
  std::vector<vision::Point2f> pts_, tracked_, from_, to_;
  std::vector<vision::LkStatus> status_;
  std::vector<std::uint8_t> inlier_;
  std::size_t pairs_ = 0;
  int corners_ = 0;
  MotionEstimate est_;
};

}  // namespace robot::moving_objects
