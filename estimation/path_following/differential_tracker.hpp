#pragma once
// Differential point tracker with a 5-parameter warp: translation, isotropic scale and an affine
// contrast change. A point's appearance in its reference (key) image, the template T(u) on a
// square patch u, is sought in the current image I as
//     I(c + s u) = g T(u) + b,
// solved by forward-additive Gauss-Newton on (cx, cy, s, g, b), coarse to fine on an image
// pyramid. The scale follows a point the robot drives towards (it grows by 20-50 % between key
// images) and the gain/bias follow the light, which a translation-only tracker (OpenCV's LK)
// absorbs as residual until the track is lost. Because the template is always the reference
// appearance, the final residual measures drift from what was taught: a track whose normalised
// residual is too high is dropped, which also removes points that jumped onto a moving object.
// Stopping rules: a step below min_step_px, the patch leaving the image, an ill-conditioned system
// (no texture, or texture along one direction only), an implausible scale or gain.
// Everything is sized in configure(); make_template() and track() allocate nothing.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "estimation/path_following/image_pyramid.hpp"

namespace robot::path_following {

struct TrackerParams {
  int patch_size = 15;           // odd, at most kMaxPatch
  int levels = 3;                // pyramid levels used (at most the pyramid's)
  int max_iterations = 15;       // per level
  double min_step_px = 0.01;     // translation step (level pixels) that ends a level
  bool estimate_scale = true;
  bool estimate_contrast = true; // false: g = 1, b = 0 fixed (the comparison in the tests)
  double max_residual = 0.35;    // RMS residual / (g * std(T)) above this: appearance drifted, dropped
  double min_eigenvalue = 4.0;   // of the translation block of J^T J / n (grey levels^2 per px^2)
  double min_scale = 0.5, max_scale = 2.5;
  double min_gain = 0.25, max_gain = 4.0;
};

enum class TrackStatus : std::uint8_t { Tracked, OutOfImage, IllConditioned, NotConverged, BadWarp, AppearanceDrift };
const char* to_string(TrackStatus s) noexcept;

struct WarpState {
  float x = 0, y = 0;            // patch centre, level-0 pixels of the current image
  float scale = 1, gain = 1, bias = 0;
};

struct TrackResult {
  TrackStatus status = TrackStatus::NotConverged;
  WarpState warp;
  float residual = 0;            // normalised RMS residual (see max_residual)
  int iterations = 0;            // over all levels
  Eigen::Matrix2f covariance = Eigen::Matrix2f::Identity();  // of (x, y), px^2
  bool ok() const { return status == TrackStatus::Tracked; }
};

// The reference appearance of one point: the patch sampled on each pyramid level of its
// reference image, with its mean and standard deviation.
struct PatchTemplate {
  static constexpr int kMaxPatch = 21;
  static constexpr int kMaxLevels = ImagePyramid::kMaxLevels;
  std::array<float, kMaxLevels * kMaxPatch * kMaxPatch> values{};
  std::array<float, kMaxLevels> stddev{};
  float x = 0, y = 0;            // where it was taken, level-0 pixels of the reference image
  std::int8_t levels = 0;        // levels with the whole patch inside the image
};

class DifferentialTracker {
 public:
  void configure(const TrackerParams& p);
  const TrackerParams& params() const { return p_; }

  // The template of the point (x, y) of `reference`; false if the patch is not inside level 0.
  bool make_template(const ImagePyramid& reference, float x, float y, PatchTemplate& t) const noexcept;
  // Tracks `t` into `current` from `guess` (position, scale, gain, bias).
  TrackResult track(const ImagePyramid& current, const PatchTemplate& t, const WarpState& guess) const noexcept;

 private:
  bool patch_inside(const ImagePyramid& im, int level, float cx, float cy, float s) const noexcept;
  TrackerParams p_;
  int half_ = 7, n_ = 225;
};

}  // namespace robot::path_following
