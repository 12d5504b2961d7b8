#pragma once
// Pyramidal Lucas-Kanade point tracking (Bouguet's formulation): at each pyramid level from the
// coarsest, Gauss-Newton iterations of the translational flow of a square window, the flow found
// at one level seeding the next finer one. With the forward-backward check (Kalal et al. 2010) a
// point is kept only when tracking it back from where it landed returns within fb_threshold_px of
// where it started, which rejects occlusions and drift that the window residual does not reveal.
// No buffers: track() works on stack windows and never allocates.
#include <cstdint>
#include <span>

#include "estimation/vision/image_pyramid.hpp"

namespace robot::vision {

struct Point2f {
  float x = 0, y = 0;
};

struct LkParams {
  int window_radius = 5;        // (2r + 1)^2 window, r <= kMaxRadius
  int max_levels = 3;           // pyramid levels used (at most what the pyramids have)
  int iterations = 12;
  double epsilon_px = 0.02;     // stop when an update is smaller
  double min_eigen = 1.0;       // smaller eigenvalue of the normal matrix per pixel (grey levels^2): a flat window is not tracked
  double max_residual = 24;     // mean |I - J| in grey levels over the window at level 0
  bool forward_backward = true;
  double fb_threshold_px = 0.7;
};

// Why a point was not tracked (kept per point for the tools' statistics).
enum class LkStatus : std::uint8_t { Ok = 0, Flat, OutOfImage, Residual, ForwardBackward };

class PyramidalLk {
 public:
  static constexpr int kMaxRadius = 10;
  void configure(const LkParams& p) { p_ = p; }
  // Tracks `from` (positions in prev) into cur: `to` receives the positions (seeded from to_guess
  // when given, else from `from`), `status` the outcome. Returns how many are Ok.
  int track(const ImagePyramid& prev, const ImagePyramid& cur, std::span<const Point2f> from, std::span<Point2f> to,
            std::span<LkStatus> status, std::span<const Point2f> to_guess = {}) const noexcept;
  const LkParams& params() const { return p_; }

 private:
  LkStatus track_one(const ImagePyramid& a, const ImagePyramid& b, Point2f p, Point2f& q) const noexcept;
  LkParams p_;
};

}  // namespace robot::vision
