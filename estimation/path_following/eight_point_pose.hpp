#pragma once
// The relative pose of two views without OpenCV (robotd links no OpenCV: start-up time): the
// linear 8-point essential matrix on normalised coordinates in a RANSAC loop with a seeded
// generator (the same frames give the same map), scored by the Sampson error, re-fitted on its
// inliers; the decomposition whose triangulated points lie in front of both cameras; then the
// shared triangulation step. Allocates nothing when `out` was reserved for the point count.
#include "estimation/path_following/two_view_geometry.hpp"

namespace robot::path_following {

void estimate_relative_pose_8pt(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                                const RelativePoseParams& p, RelativePose& out);

}  // namespace robot::path_following
