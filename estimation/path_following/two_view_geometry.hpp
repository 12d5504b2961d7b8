#pragma once
// Two-view geometry shared by the relative-pose solvers: the result type, linear triangulation,
// and the step every solver ends with (cheirality, reprojection and parallax checks on the
// triangulated inliers). Eigen only.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimation/path_following/pinhole_camera.hpp"

namespace robot::path_following {

struct RelativePoseParams {
  double inlier_threshold_px = 1.0;
  double confidence = 0.999;
  int max_iterations = 1000;
  double max_reprojection_px = 2.0;  // a triangulated point with a larger error in either view is dropped
  double min_parallax_deg = 0.3;     // rays closer than this: depth undetermined, dropped
};

struct RelativePose {
  bool ok = false;
  // X_b = R X_a + t: the second camera's frame from the first's, |t| = 1.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  int inliers = 0;
  std::vector<std::uint8_t> inlier;     // per correspondence
  std::vector<Eigen::Vector3d> points;  // per correspondence, first camera's frame (valid where good[i])
  std::vector<std::uint8_t> good;       // inlier, in front of both cameras, small error, enough parallax
  double reprojection_rms_px = 0;       // over the good points, both views
  int good_points = 0;
  // Solver scratch (normalised coordinates), kept with the result so that a caller who reuses one
  // RelativePose, reserved for its largest point count, solves without allocating.
  std::vector<Eigen::Vector2d> norm_a, norm_b;
  void reserve(std::size_t n);
  // Back to "no pose" for n correspondences (sizes the vectors: no allocation within capacity).
  void reset(std::size_t n);
};

// A relative-pose solver: a, b are pixel coordinates of the same points in two images; the result
// goes into `out` (reset first), whose buffers are reused.
using RelativePoseSolver = void (*)(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a,
                                    std::span<const Eigen::Vector2d> b, const RelativePoseParams& p, RelativePose& out);

// Linear (DLT) triangulation from two views, X in the first camera's frame; false if degenerate.
bool triangulate(const PinholeCamera& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, Eigen::Vector3d& X);

// Fills out.points/good/reprojection_rms_px/good_points/ok from out.R, out.t and out.inlier.
void finish_two_view(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                     const RelativePoseParams& p, RelativePose& out);

}  // namespace robot::path_following
