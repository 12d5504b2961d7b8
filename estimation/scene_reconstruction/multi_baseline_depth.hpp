#pragma once
// Initial depth of a new feature by a correlation search along its epipolar line in several earlier
// frames at once (multi-baseline stereo, Okutomi & Kanade 1993): for each depth hypothesis the 3D
// point on the feature's ray is projected into every earlier frame (through the lens, so the
// "line" bends with the distortion) and the SADs of the 16x16 windows are summed; the minimum
// wins. No explicit triangulation. Summing over baselines removes most of the single-pair
// ambiguities on repetitive texture; minima that are still flat (low texture, no parallax) or
// ambiguous (a second minimum almost as deep) are refused.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/scene_reconstruction/camera_rig.hpp"
#include "estimation/scene_reconstruction/frame_history.hpp"

namespace robot::scene {

struct DepthSearchParams {
  double min_depth_m = 0.4, max_depth_m = 15.0;  // z-depth range of the hypotheses
  int hypotheses = 48;                           // uniform in inverse depth
  int window_half_px = 8;                        // 16x16 windows
  int max_frames = 4;                            // earlier frames summed
  int frame_stride = 2;                          // use frames 2, 4, 6, 8 back (longer baselines)
  double min_baseline_m = 0.03;                  // the longest baseline must be at least this
  double flat_ratio = 0.25;                      // refuse when (median - min) / median is below
  double ambiguity_ratio = 0.8;                  // refuse when another minimum is within this of the best
  int ambiguity_exclusion = 3;                   // hypotheses either side of the best that do not count
  double basin_fraction = 0.15;                  // the basin: costs within this of the way to the median
  double max_relative_sigma = 0.08;              // refuse when the basin is wider than this (sigma / depth)
};

struct DepthEstimate {
  bool valid = false;
  double depth_m = 0;       // z in the camera
  double sigma_depth_m = 0;
  double cost = 0;          // mean absolute difference per pixel at the minimum
  enum class Refusal : std::uint8_t { None, NoBaseline, OutOfView, Flat, Ambiguous } refusal = Refusal::None;
};

class MultiBaselineDepth {
 public:
  void configure(const DepthSearchParams& p) {
    p_ = p;
    cost_.assign(static_cast<std::size_t>(p.hypotheses), 0.0);
    sorted_.assign(static_cast<std::size_t>(p.hypotheses), 0.0);
    cam_world_.assign(static_cast<std::size_t>(p.max_frames) + 1, Eigen::Isometry3d::Identity());
  }
  // Depth of the feature at distorted pixel (x, y) of the newest frame of `history`.
  DepthEstimate search(const CameraRig& rig, const FrameHistory& history, int x, int y);
  const DepthSearchParams& params() const { return p_; }

 private:
  double cost_at(const CameraRig& rig, const FrameHistory& h, int x, int y, const Eigen::Vector3d& ray, double inv_depth,
                 int frames) const;
  DepthSearchParams p_;
  std::vector<double> cost_, sorted_;
  std::vector<Eigen::Isometry3d> cam_world_;  // per earlier frame k: its T_cam_world, once per search
};

}  // namespace robot::scene
