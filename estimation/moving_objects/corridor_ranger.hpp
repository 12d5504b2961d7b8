#pragma once
// The nearest thing in the robot's driving corridor, from the rectified stereo pair: a sparse grid
// of left-image points over the rows that look between a little below and well above the
// horizontal (the floor near the robot is left out: its false matches would triangulate above the
// floor, in the corridor), each matched along its row by the sum of absolute differences over the
// whole disparity range with a texture, a uniqueness and a left-right check, triangulated and moved into the
// base frame; the points inside the corridor (half width, height band, look-ahead) are obstacle
// points, and the nearest one with a few others within support_depth_m behind it is the obstacle
// (one stray match does not stop the robot).
// This is what the person-following pipeline feeds the safety supervisor's obstacle stop with: it
// sees a person standing or walking across in front of the robot whether or not the motion mask
// or the tracker has them, and the followed person too (the supervisor then keeps the robot from
// running into them whatever the following law wishes).
// Healthy when enough of the textured samples found a match: a blank view is not a clear corridor.
// configure() allocates the grid and buffers; range() never allocates.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/moving_objects/stereo_localiser.hpp"

namespace robot::moving_objects {

struct CorridorRangerParams {
  int max_disparity_px = 64;     // 0.5 m at the simulated rig's 266 px x 0.12 m
  int min_disparity_px = 4;      // beyond ~8 m nothing is "ahead" for the stop
  int window_radius = 2;         // (2r + 1)^2 SAD window
  int step_x_px = 4, step_y_px = 6;
  double min_elevation_deg = -12;  // rays lower than this (the floor within a few metres) are not sampled
  double max_elevation_deg = 20;
  double min_texture = 2.0;      // mean |horizontal gradient| in the window, grey levels
  double uniqueness = 0.15;      // the second best (more than 1 px away) must cost (1 + u) x the best
  double corridor_half_width_m = 0.45;
  double min_height_m = 0.15, max_height_m = 1.9;
  double look_ahead_m = 5.0;
  int min_support = 12;          // obstacle points within support_depth_m of the nearest, itself included
  double support_depth_m = 0.25;
  double min_matched_fraction = 0.15;  // fewer of the textured samples matched: unhealthy
};

struct CorridorRange {
  bool healthy = false;
  bool found = false;
  double distance_m = 0;  // forward (base x) to the nearest supported obstacle point
  int samples = 0, textured = 0, matched = 0, in_corridor = 0, support = 0;
};

class CorridorRanger {
 public:
  // base_to_optical: the left camera's optical frame in base_link (points optical -> base).
  void configure(int width, int height, const StereoRig& rig, const Eigen::Isometry3d& base_to_optical, const CorridorRangerParams& p);
  CorridorRange range(const std::uint8_t* left, const std::uint8_t* right, int stride) noexcept;
  const CorridorRangerParams& params() const { return p_; }
  int samples() const { return static_cast<int>(xs_.size()); }

 private:
  CorridorRangerParams p_;
  int w_ = 0, h_ = 0;
  StereoRig rig_;
  Eigen::Isometry3d base_to_optical_ = Eigen::Isometry3d::Identity();
  std::vector<std::int16_t> xs_, ys_;  // the grid, fixed at configure
  std::vector<float> ahead_;           // forward distances of this frame's corridor points
};

}  // namespace robot::moving_objects
