#pragma once
// The target's position from a rectified stereo pair, as published: points of the target's window
// in the left image (a grid, textured points only) are matched along the same row of the right
// image within the maximum disparity by normalised cross-correlation, a match counts when its
// correlation is above a threshold, each accepted match is triangulated by least squares from the
// two rays, and the target is the average of the accepted positions. Beyond the paper: matches
// are kept only within a band around their median disparity (the window's corners see the wall
// behind), and a disparity prior (the tracked target's last one) narrows the search, so that a
// person stepping between the robot and its target is not averaged in.
// Distance d = sqrt(X^2 + Z^2) on the ground plane of the camera, bearing phi = atan2(-X, Z)
// (positive to the left, REP-103). No buffers: locate() never allocates.
#include <cstdint>

#include <Eigen/Core>

#include "estimation/moving_objects/appearance_histogram.hpp"

namespace robot::moving_objects {

struct StereoRig {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // rectified pinhole, both cameras
  double baseline_m = 0;                   // right camera along the left one's +x
};

struct StereoLocaliserParams {
  int max_disparity_px = 64;
  int min_disparity_px = 1;
  int patch_radius = 3;        // (2r + 1)^2 correlation window
  double min_ncc = 0.85;
  int sample_step = 3;         // grid over the window
  double min_patch_std = 4.0;  // grey levels: a flat patch is not matched
  double median_band = 0.15;   // keep disparities within this fraction of the median (at least 1 px)
  double prior_band = 0.35;    // with a disparity prior, search within this fraction of it (at least 3 px)
  int min_accepted = 6;
};

struct StereoFix {
  bool ok = false;
  Eigen::Vector3d p_cam = Eigen::Vector3d::Zero();  // optical frame (x right, y down, z forward)
  double distance_m = 0, bearing_rad = 0;
  double disparity_px = 0;
  double distance_std_m = 0, bearing_std_rad = 0;
  int candidates = 0, matched = 0, accepted = 0;
};

// Least-squares triangulation of a rectified correspondence (xl, y) <-> (xr, y).
Eigen::Vector3d triangulate_rectified(const StereoRig& rig, double xl, double xr, double y) noexcept;

class StereoLocaliser {
 public:
  void configure(const StereoRig& rig, const StereoLocaliserParams& p) {
    rig_ = rig;
    p_ = p;
  }
  // disparity_prior <= 0: search the whole range.
  StereoFix locate(const std::uint8_t* left, const std::uint8_t* right, int stride, int width, int height, const ImageWindow& win,
                   double disparity_prior = 0) const noexcept;
  // The same within disparities [dmin, dmax] only, sampling every `step` pixels (0: the params'):
  // the tracker's look for someone nearer than its target (larger disparities) in the target's window.
  StereoFix locate_between(const std::uint8_t* left, const std::uint8_t* right, int stride, int width, int height, const ImageWindow& win,
                           int dmin, int dmax, int step = 0) const noexcept;
  const StereoRig& rig() const { return rig_; }
  const StereoLocaliserParams& params() const { return p_; }

 private:
  StereoRig rig_;
  StereoLocaliserParams p_;
};

}  // namespace robot::moving_objects
