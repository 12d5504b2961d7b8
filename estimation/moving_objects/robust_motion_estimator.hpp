#pragma once
// The ego-motion between two frames from tracked corners, robust to the corners on moving things:
// - TwoPass: the published selection -- fit on all correspondences, keep those whose transfer
//   error is under a threshold, refit. The threshold is max(threshold_px, relative x the median
//   transfer error of the previous fit): with 30 % of the corners on walking people the first fit
//   is dragged off by several pixels, and a fixed threshold alone would then reject the background
//   as well as the people. `passes` bounds the fits: 2 is the published method; by default the
//   selection is repeated until it stops changing (at most 10 fits), because on the follow
//   world's frames with 25-38 % of the corners on people the second fit is still 1.3-2.6 px off
//   and a fixed third fit up to 1.5 px (0.1-1.2 px once converged).
// - Ransac: minimal samples, the hypothesis with the least MSAC cost (truncated squared error),
//   adaptive iteration count, refit on the inliers (twice), then twice more on the inliers within
//   3 robust sigmas of their own residuals (min_threshold_px..threshold_px): corners on a slow
//   mover pass the fixed threshold a pixel off and pull the fit (1.5 px off at 25 % on people,
//   0.4 px with these refits).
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
  double min_threshold_px = 0.6;    // Ransac's final refits: 3 sigma of the inliers, within [this, threshold_px]
  double relative_threshold = 1.0;  // TwoPass: x median transfer error of the previous fit
  int passes = 10;                  // TwoPass fits at most (2: the published two-pass); fewer once the selection repeats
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
  std::vector<std::int32_t> all_, inl_, prev_inl_;
  std::vector<double> err_, scratch_;
  std::uint64_t rng_ = 1;
};

}  // namespace robot::moving_objects
