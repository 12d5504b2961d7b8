#pragma once
// A particle filter over the target's image position and velocity, for a target seen from a
// moving camera. Each frame the particles are first carried by the ego-motion homography (where
// the background went, a still target went too), then by a constant-velocity model over the frame
// interval with white-acceleration noise. The likelihood of a particle multiplies the fraction of
// moving pixels in its window (the published cue) by the appearance match of the window against
// the target's histogram (beyond the paper: a crossing person does not capture the track, and a
// person standing still -- no motion -- is kept on appearance). Systematic resampling when the
// effective sample size falls under a fraction of the particles.
//
// States: Searching (no target: the largest upright group of motion blobs that persists for
// acquire_frames frames becomes the target), Tracking (the estimate's appearance match is above
// track_confidence), Lost (matched too poorly for lost_after_s: the particles spread wider and the
// track comes back when the match is above reacquire_confidence again; after give_up_s the filter
// searches anew, still asking a new target to look like the old one).
// Identity (beyond the paper; fed by MovingObjectTracker's stereo checks after each step): a window
// the stereo pair shows to hold someone nearer than the target, or a depth the target cannot have
// reached, is an occluder -- particles inside it weigh occluder_weight for occluder_hold_s after it
// was last seen (carried by the ego-motion and its own image velocity), nothing is learnt, and an
// estimate sitting on it is a miss (Lost after lost_after_s of them). The track comes back only on
// a frame whose appearance reaches reacquire_confidence and whose depth the stereo check confirms.
// The particles an occluder holds are put back around the target's last confirmed position carried
// on at its velocity (the target's hypothesis coasts behind the occluder).
// configure() allocates; step(), mark_occluder() and confirm() never allocate.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "estimation/moving_objects/appearance_histogram.hpp"
#include "estimation/moving_objects/motion_mask.hpp"
#include "estimation/moving_objects/sampling.hpp"

namespace robot::moving_objects {

enum class TrackState : std::uint8_t { Searching, Tracking, Lost };
const char* to_string(TrackState s);

struct ParticleTrackerParams {
  int particles = 300;
  double accel_std_pxps2 = 120;    // constant-velocity model's white acceleration
  double diffusion_px = 2.5;       // per frame, on top
  double lost_diffusion_px = 7.0;  // per frame while Lost
  double appearance_gain = 25;     // likelihood factor exp(-gain (1 - Bhattacharyya))
  double motion_floor = 0.15;      // likelihood factor (floor + moving fraction of the window)
  double track_confidence = 0.72;  // appearance match of the estimate: under it the frame is a miss
  double reacquire_confidence = 0.8;
  double acquire_similarity = 0.7; // a new target after a loss must match the old appearance this well
  int acquire_frames = 3;
  double acquire_gate_px = 30;
  int min_blob_height_px = 30;
  double lost_after_s = 0.4;
  double give_up_s = 8.0;
  double ess_fraction = 0.5;
  float learning_rate = 0.03F;
  double learn_confidence = 0.88;
  int histogram_step = 3;
  float min_half_px = 6, max_half_w_px = 70, max_half_h_px = 100;
  double velocity_damping_lost = 0.85;  // per frame while Lost
  double occluder_weight = 0.05;        // likelihood factor of a particle inside a known occluder
  double occluder_hold_s = 0.5;         // an occluder not seen again is forgotten after this
  bool learn_in_step = true;            // false: the appearance is learnt in confirm() only
  std::uint64_t seed = 7;
};

struct TrackEstimate {
  std::int64_t timestamp_ns = 0;
  TrackState state = TrackState::Searching;
  ImageWindow window;
  float vx_pxps = 0, vy_pxps = 0;
  Eigen::Matrix2f cov_px2 = Eigen::Matrix2f::Identity() * 1e6F;  // position covariance of the particles
  double confidence = 0;  // appearance match of the estimate (Bhattacharyya, 0..1)
  double moving_fraction = 0;
  double ess = 0;
  double unseen_s = 0;   // since the last confident frame
  bool acquired = false; // this frame started a track
  bool healthy = false;  // Tracking with a confident match
};

struct Particle {
  float x = 0, y = 0, vx = 0, vy = 0;
  float w = 0;
};

class ParticleTracker {
 public:
  void configure(int width, int height, const ParticleTrackerParams& p);
  void reset();
  // H: previous -> current frame (identity when unknown); mask: motion of the current frame.
  const TrackEstimate& step(std::int64_t t_ns, const Eigen::Matrix3d& H, const MotionMask& mask, const std::uint8_t* img,
                            int stride) noexcept;
  // After step(): someone else (stereo: nearer than the target) is at `occluder`; estimate_rejected:
  // the estimate's own window is them, so this frame is a miss and is not healthy.
  void mark_occluder(const ImageWindow& occluder, bool estimate_rejected) noexcept;
  // After step(): the stereo check found the estimate at the target's depth (or could not tell);
  // a Lost track matching reacquire_confidence is re-acquired; learn: update the appearance model.
  void confirm(const std::uint8_t* img, int stride, bool learn) noexcept;
  bool occluder_active() const { return occluder_left_s_ > 0; }
  const ImageWindow& occluder() const { return occluder_; }
  double doubt_s() const { return doubt_s_; }
  // The window's size from elsewhere (stereo distance and a person's metric size); clamped.
  void set_window_size(float half_w, float half_h) noexcept;
  const TrackEstimate& estimate() const { return est_; }
  const AppearanceHistogram& model() const { return model_; }
  std::span<const Particle> particles() const { return particles_; }
  const ParticleTrackerParams& params() const { return p_; }

 private:
  void search(const MotionMask& mask, const std::uint8_t* img, int stride, const Eigen::Matrix3d& H) noexcept;
  void start_track(const ImageWindow& win, const AppearanceHistogram& h) noexcept;
  void predict(double dt, const Eigen::Matrix3d& H) noexcept;
  void weigh(const MotionMask& mask, const std::uint8_t* img, int stride) noexcept;
  void resample() noexcept;
  void summarise(const MotionMask& mask, const std::uint8_t* img, int stride) noexcept;

  ParticleTrackerParams p_;
  int w_ = 0, h_ = 0;
  std::vector<Particle> particles_, spare_;
  std::vector<double> cumulative_;
  SeededRng rng_;
  AppearanceHistogram model_, scratch_;
  bool has_model_ = false;
  TrackEstimate est_;
  std::int64_t last_t_ = -1;
  float half_w_ = 20, half_h_ = 30;
  // Searching: the candidate followed over frames.
  ImageWindow candidate_;
  int candidate_frames_ = 0;
  double miss_s_ = 0, lost_s_ = 0;
  double last_dt_ = 0.08;
  // Identity: the occluder's window (in the current frame), its own image velocity, how long it is
  // still remembered, and the time the estimate has sat on someone else.
  ImageWindow occluder_;
  float occ_vx_ = 0, occ_vy_ = 0;
  double occluder_left_s_ = 0, doubt_s_ = 0;
  // The target where it was last confirmed, carried on at its velocity: the particles the occluder
  // took are put back around it.
  ImageWindow anchor_;
  float anchor_vx_ = 0, anchor_vy_ = 0;
  bool has_anchor_ = false;
  void learn(const std::uint8_t* img, int stride) noexcept;
};

}  // namespace robot::moving_objects
