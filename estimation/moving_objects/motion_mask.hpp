#pragma once
// Independent motion from a moving camera: the previous frame warped into the current one with the
// ego-motion homography, the difference smoothed with a 3x3 Gaussian, thresholded at a multiple of
// the difference's own noise level (its median absolute value, so that a brighter scene or a
// noisier sensor does not change what counts as motion), cleaned by morphology (an opening removes
// single-pixel residue of parallax and noise, a closing joins a walker's limbs into one region)
// and cut into connected blobs within size limits. The border the warp leaves undefined (pixels
// whose source falls outside the previous frame) is never motion.
// Buffers are allocated in configure(); step() never allocates.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace robot::moving_objects {

struct MotionMaskParams {
  double threshold_sigmas = 4.0;  // x the robust noise sigma of the smoothed difference
  double min_threshold = 6.0;     // grey levels: the floor on a very clean image
  int border_px = 3;              // margin kept off the undefined warp border and the image edge
  int close_iterations = 2;       // 3x3 dilations (then as many erosions) joining a walker's parts
  int min_blob_px = 40, max_blob_px = 40000;
  int max_blobs = 32;
};

struct MotionBlob {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive bounding box
  int area = 0;
  float cx = 0, cy = 0;  // centroid
};

// Groups blobs whose boxes, grown by margin_px, overlap (a walker's legs, arms and head are often
// separate blobs) into at most out.size() detections, largest first; returns how many.
int merge_blobs(std::span<const MotionBlob> in, int margin_px, std::span<MotionBlob> out) noexcept;

class MotionMask {
 public:
  void configure(int width, int height, const MotionMaskParams& p);
  // H maps prev pixels to cur pixels (the ego-motion from RobustMotionEstimator).
  void step(const std::uint8_t* prev, int prev_stride, const std::uint8_t* cur, int cur_stride, const Eigen::Matrix3d& H) noexcept;

  int width() const { return w_; }
  int height() const { return h_; }
  const std::uint8_t* mask() const { return mask_.data(); }   // 255 = moving, after morphology
  const std::uint8_t* valid() const { return valid_.data(); } // 1 = the warp defines the pixel
  std::span<const MotionBlob> blobs() const { return blobs_; }
  double noise_sigma() const { return sigma_; }
  double threshold() const { return threshold_; }
  int moving_pixels() const { return moving_; }
  // Moving pixels in the inclusive box (clipped to the image), from the mask's integral image.
  int count_in(int x0, int y0, int x1, int y1) const noexcept;
  const std::uint8_t* warped() const { return warped_.data(); }

 private:
  void morphology() noexcept;
  void label_blobs() noexcept;
  MotionMaskParams p_;
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> warped_, valid_, mask_, tmp_;
  std::vector<float> diff_, smooth_;
  std::vector<std::int32_t> integral_, labels_, stack_;
  std::vector<MotionBlob> blobs_;
  std::vector<std::uint32_t> hist_;
  double sigma_ = 0, threshold_ = 0;
  int moving_ = 0;
};

}  // namespace robot::moving_objects
