#pragma once
// Closed-form rigid registration of 3D point pairs (Arun 1987 / Umeyama 1991, no scale: the SVD of
// the cross-covariance) inside RANSAC, with the checks that keep a bad registration from being
// returned as good: too few pairs, a low inlier ratio, (nearly) collinear inliers, a large residual.
// Buffers are sized in configure(); estimate() allocates nothing and is deterministic.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace robot::vision {

// T minimising sum w_i |T src_i - dst_i|^2 over the given indices (all if empty), w_i = 1 when no
// weights are given. False if degenerate.
bool rigid_transform_svd(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                         std::span<const std::uint16_t> indices, Eigen::Isometry3d& T,
                         std::span<const double> weights = {}) noexcept;

struct RansacParams {
  int max_iterations = 300;
  double confidence = 0.999;
  double inlier_threshold_m = 0.03;
  int min_inliers = 8;
  double min_inlier_ratio = 0.3;
  double max_rms_m = 0.03;
  double min_spread_m = 0.05;       // second principal axis of the inliers: below it they are a line
  std::uint64_t seed = 0x5eedULL;
};

enum class RegistrationStatus : std::uint8_t { Ok, TooFewPairs, TooFewInliers, LowInlierRatio, Collinear, LargeResidual };
const char* to_string(RegistrationStatus s);

struct RigidRegistration {
  RegistrationStatus status = RegistrationStatus::TooFewPairs;
  bool valid() const { return status == RegistrationStatus::Ok; }
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // maps src points onto dst points
  double rms_m = 0;                // inliers' residual after the refit
  int pairs = 0, inliers = 0;
  double inlier_ratio = 0;
  double spread_m = 0;             // sqrt of the second eigenvalue of the inliers' covariance
  int iterations = 0;
};

class RansacRigid {
 public:
  void configure(std::size_t max_pairs, const RansacParams& p = {});
  // sigma_m (optional): each pair's expected residual; the fit weighs pairs by 1 / sigma^2 and a
  // pair is an inlier within max(inlier_threshold_m, 3 sigma).
  RigidRegistration estimate(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                             std::span<const double> sigma_m = {}) noexcept;
  std::span<const std::uint16_t> inlier_indices() const { return {best_.data(), n_best_}; }
  const RansacParams& params() const { return p_; }

 private:
  int count_inliers(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst, const Eigen::Isometry3d& T,
                    std::vector<std::uint16_t>& out, std::size_t& n) const noexcept;
  std::vector<double> weights_, threshold2_;
  RansacParams p_;
  std::vector<std::uint16_t> current_, best_;
  std::size_t n_current_ = 0, n_best_ = 0;
};

}  // namespace robot::vision
