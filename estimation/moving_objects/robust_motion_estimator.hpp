#pragma once
// The ego-motion between two frames from tracked corners, robust to the corners on moving things:
// - TwoPass: the published selection -- fit on all correspondences, keep those whose transfer
//   error is under a threshold, refit. The threshold is max(threshold_px, relative x the median
//   transfer error of the previous fit): with 30 % of the corners on walking people the first fit
//   is dragged off by several pixels, and a fixed threshold alone would then reject the background
//   as well as the people. `passes` counts the fits: 2 is the published method; the default 3
//   repeats the selection once more, because on the follow world's frames with 25-30 % of the
//   corners on people the second fit is still 1.3-2.1 px off (0.4-0.8 px after the third).
// - Ransac: minimal samples, the hypothesis with the least MSAC cost (truncated squared error),
//   adaptive iteration count, refit on the inliers (twice).
// - Lmeds: the hypothesis with the least median squared error, inliers within 2.5 robust sigmas,
//   refit. Needs more than half of the points on the background.
// - None: one least-squares fit on all (the baseline the robust methods are judged against).
// configure() allocates the index and error buffers; estimate() never allocates, and its random
// samples come from a generator seeded in configure()/reset() (bit-identical runs).
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/moving_objects/motion_models.hpp"

namespace robot::moving_objects {

enum class RobustMethod : std::uint8_t { None, TwoPass, Ransac, Lmeds };
const char* to_string(RobustMethod m);

struct RobustMotionParams {
  MotionModel model = MotionModel::Perspective;
  RobustMethod method = RobustMethod::TwoPass;
  double threshold_px = 1.5;        // inlier transfer error (TwoPass floor, Ransac threshold)
  double relative_threshold = 1.0;  // TwoPass: x median transfer error of the previous fit
  int passes = 3;                   // TwoPass fits (2: the published two-pass)
  int max_iterations = 300;         // Ransac / Lmeds hypotheses
  double confidence = 0.995;        // Ransac's adaptive stop
  int min_inliers = 12;             // fewer: the estimate is not healthy
  double min_inlier_fraction = 0.3;
  std::uint64_t seed = 1;
};

struct MotionEstimate {
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();  // previous -> current, H(2,2) = 1
  int matches = 0, inliers = 0;
  double rms_transfer_px = 0;  // over the inliers
  int iterations = 0;
  bool healthy = false;
};

class RobustMotionEstimator {
 public:
  void configure(const RobustMotionParams& p, int max_points);
  void reset();
  // a[i] -> b[i]; inlier (optional, same size) receives 1 for the inliers.
  MotionEstimate estimate(std::span<const Point2f> a, std::span<const Point2f> b, std::span<std::uint8_t> inlier = {}) noexcept;
  const RobustMotionParams& params() const { return p_; }

 private:
  bool two_pass(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept;
  bool ransac(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept;
  bool lmeds(std::span<const Point2f> a, std::span<const Point2f> b, Eigen::Matrix3d& H, int& iterations) noexcept;
  // Indices of the pairs with squared error under thr2 into inl_, their count.
  int select(std::span<const Point2f> a, std::span<const Point2f> b, const Eigen::Matrix3d& H, double thr2) noexcept;
  bool draw_sample(std::span<const Point2f> a, int n, std::int32_t* out) noexcept;
  std::uint64_t next() noexcept;

  RobustMotionParams p_;
  std::vector<std::int32_t> all_, inl_;
  std::vector<double> err_, scratch_;
  std::uint64_t rng_ = 1;
};

}  // namespace robot::moving_objects
