#pragma once
// The whole method on one rectified stereo pair per frame: the ego-motion homography from the left
// images (corners on the tracked target left out), the motion mask of the warped difference, the
// particle filter over the target's image position, and the stereo fix of the target's window
// (its disparity prior from the last fix, its window size from the fix's distance and a person's
// metric size). The output carries the tracker's state, the fix with its uncertainty and a health
// flag: healthy only when tracking confidently with a stereo fix.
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
};

struct TargetObservation {
  std::int64_t timestamp_ns = 0;
  TrackEstimate track;
  StereoFix fix;
  MotionEstimate ego;
  int moving_pixels = 0, blobs = 0;
  bool healthy = false;  // tracking confidently and localised by stereo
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
};

}  // namespace robot::moving_objects
