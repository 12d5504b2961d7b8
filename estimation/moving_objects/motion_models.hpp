#pragma once
// Least-squares fits of the image motion between two frames from point correspondences: the
// perspective (8-DOF) homography by the normalised direct linear transform (Hartley: both point
// sets moved to their centroid and scaled to a mean distance of sqrt(2), the null vector of the
// stacked 2n x 9 system taken as the last right singular vector -- of its 9x9 normal matrix, which
// has the same right singular vectors and keeps the SVD fixed-size), and for comparison the affine
// (6-DOF) and Euclidean (rotation + translation, 3-DOF) models. Every fit works on an index subset
// of the correspondences and allocates nothing.
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "estimation/vision/pyramidal_lk.hpp"

namespace robot::moving_objects {

using vision::Point2f;

enum class MotionModel : std::uint8_t { Euclidean, Affine, Perspective };

// Correspondences a model needs at least.
constexpr int minimal_sample(MotionModel m) { return m == MotionModel::Perspective ? 4 : m == MotionModel::Affine ? 3 : 2; }
const char* to_string(MotionModel m);

// Fits `model` to the pairs a[idx[k]] -> b[idx[k]]. Returns false for too few or degenerate points
// (H is then untouched). H maps a to b with H(2,2) = 1.
bool fit_motion(MotionModel model, std::span<const Point2f> a, std::span<const Point2f> b, std::span<const std::int32_t> idx,
                Eigen::Matrix3d& H) noexcept;

// Squared transfer error |H a - b|^2 (a point mapped to infinity gets a huge error).
inline double transfer_error_sq(const Eigen::Matrix3d& H, const Point2f& a, const Point2f& b) noexcept {
  const double x = a.x, y = a.y;
  const double w = H(2, 0) * x + H(2, 1) * y + H(2, 2);
  if (w <= 1e-9) return 1e18;
  const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w - b.x;
  const double v = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w - b.y;
  return u * u + v * v;
}

// Mean distance between where H1 and H2 send the points of a grid over a width x height image
// (every step pixels): how far apart two motion estimates are, over the image.
double mean_transfer_difference(const Eigen::Matrix3d& H1, const Eigen::Matrix3d& H2, int width, int height, int step = 8) noexcept;

}  // namespace robot::moving_objects
