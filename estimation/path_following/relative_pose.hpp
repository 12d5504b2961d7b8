#pragma once
// The relative pose of two views by the 5-point algorithm (Nister) in OpenCV's USAC loop
// (MAGSAC++ scoring, local optimisation on the inliers) and recoverPose's cheirality test, then
// the shared triangulation step. The offline teach tool uses it; robotd, which does not link
// OpenCV, uses the 8-point solver (eight_point_pose.hpp). Allocates (OpenCV).
#include "estimation/path_following/two_view_geometry.hpp"

namespace robot::path_following {

void estimate_relative_pose(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                            const RelativePoseParams& p, RelativePose& out);

}  // namespace robot::path_following
