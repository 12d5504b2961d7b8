#pragma once
// The whole method on one rectified stereo pair per frame: the ego-motion homography from the left
// images (corners on the tracked target left out), the motion mask of the warped difference, the
// particle filter over the target's image position, and the stereo fix of the target's window
// (its disparity prior from the last fix, its window size from the fix's distance and a person's
// metric size). The output carries the tracker's state, the fix with its uncertainty and a health
// flag: healthy only when tracking confidently with a stereo fix.
// Identity (beyond the paper: a person crossing between the robot and its target must not capture
// the track). The target's depth is remembered from its last healthy fix (identity_memory_s). Each
// frame the target's window is also searched for someone nearer (disparities above the target's by
// occluder_margin, a coarser grid): an occluder found there is handed to the particle filter, which
// stops learning and keeps its particles off it; when the occluder holds more of the window than
// the target's own depth does, or the window's fix is further from the remembered depth than
// depth_gate_m + depth_gate_rate_mps x its age (the depth gate), the frame's estimate is rejected:
// not healthy, no fix handed on, no window resize, no prior update. The track is taken again on a
// frame that matches the appearance and passes the depth gate (re-acquisition by appearance and
// depth).
// configure() allocates everything; step() never allocates.
#include <cstdint>
#include <vector>

#include "estimation/moving_objects/ego_motion.hpp"
#include "estimation/moving_objects/motion_mask.hpp"
#include "estimation/moving_objects/particle_tracker.hpp"
#include "estimation/moving_objects/stereo_localiser.hpp"

namespace robot::moving_objects {

struct MovingObjectParams {
  EgoMotionParams ego;
  MotionMaskParams mask;
  ParticleTrackerParams tracker;
  StereoLocaliserParams stereo;
  // The tracked window's metric half size (a person's torso), turned into pixels by the distance.
  double target_half_width_m = 0.15, target_half_height_m = 0.22;
  double prior_max_age_s = 1.0;  // a disparity prior older than this is not used
  bool identity_checks = true;    // false: the published method with the appearance term only
  double identity_memory_s = 3.0; // the target's depth is trusted this long after its last healthy fix
  double depth_gate_m = 0.35, depth_gate_rate_mps = 0.4;
  double occluder_margin = 0.12;   // nearer than the target: disparity above its by this fraction
  int occluder_sample_step = 6;   // grid of the look for an occluder (pixels)
  int occluder_min_points = 10;   // accepted points (on that grid) for an occluder to count
  double occluder_share = 0.5;    // ... and at least this share of the target's own (on the same grid)
  double occluder_reject_share = 1.0;  // an occluder with more than this share of them rejects the estimate
};

struct TargetObservation {
  std::int64_t timestamp_ns = 0;
  TrackEstimate track;
  StereoFix fix;
  MotionEstimate ego;
  int moving_pixels = 0, blobs = 0;
  bool healthy = false;  // tracking confidently and localised by stereo
  bool occluded = false;        // someone nearer than the target was found in its window
  bool depth_rejected = false;  // the estimate was rejected by the identity checks (fix withheld)
  StereoFix occluder;           // the nearer one's fix, when occluded
};

class MovingObjectTracker {
 public:
  void configure(int width, int height, const StereoRig& rig, const MovingObjectParams& p);
  void reset();
  const TargetObservation& step(std::int64_t t_ns, const std::uint8_t* left, const std::uint8_t* right, int stride) noexcept;

  const TargetObservation& observation() const { return obs_; }
  const MotionMask& mask() const { return mask_; }
  const ParticleTracker& tracker() const { return tracker_; }
  const EgoMotion& ego_motion() const { return ego_; }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  MovingObjectParams p_;
  int w_ = 0, h_ = 0;
  StereoRig rig_;
  EgoMotion ego_;
  MotionMask mask_;
  ParticleTracker tracker_;
  StereoLocaliser stereo_;
  std::vector<std::uint8_t> prev_left_;
  bool has_prev_ = false;
  TargetObservation obs_;
  double prior_disparity_ = 0;
  std::int64_t prior_t_ = 0;
  double identity_z_ = 0;  // the target's depth at its last healthy fix (0: none)
  std::int64_t identity_t_ = 0;
  void check_identity(std::int64_t t_ns, const std::uint8_t* left, const std::uint8_t* right, int stride) noexcept;
};

}  // namespace robot::moving_objects
