#pragma once
// Guided matching of tracked features to the corners detected in a new frame. Each feature brings
// its last position, the prediction of its 3D estimate projected into the new camera, and its
// appearance (a small window); each corner within the maximum image speed of the feature's last
// position is a hypothesis with the cost
//   w1 * |c - prediction|^2 / r^2 + w2 * d_epipolar(c) / r + w3 * SAD / (255 * window pixels)
// (r = the maximum image speed in px, d_epipolar from the odometry's essential matrix in ideal
// pixels: each term about 1 for a bad hypothesis; weights 1, 3, 20 as published), and the
// hypotheses are assigned greedily by increasing cost, each feature and corner once, up to a
// rejection threshold. Allocation-free after configure().
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "estimation/vision/fast_detector.hpp"

namespace robot::scene {

struct GuidedMatchParams {
  double w_prediction = 1.0, w_epipolar = 3.0, w_sad = 20.0;
  double max_image_speed_px = 40.0;
  double max_cost = 2.0;
  int patch_half_px = 4;  // 8x8 windows
  int max_hypotheses = 16384;
};

inline constexpr int kPatchSide = 8;
using Patch = std::array<std::uint8_t, kPatchSide * kPatchSide>;

struct MatchQuery {
  Eigen::Vector2f last_px;       // distorted pixel where it was last seen
  Eigen::Vector2f predicted_px;  // distorted pixel its estimate projects to
  Eigen::Vector3d epipolar_line; // in the new frame's ideal pixels (a, b, c), a^2 + b^2 = 1; zero = none
  const Patch* patch = nullptr;
};

struct MatchCandidate {
  Eigen::Vector2f px;     // distorted pixel (the corner)
  Eigen::Vector2f ideal;  // ideal pixel
};

class GuidedMatcher {
 public:
  void configure(const GuidedMatchParams& p, int max_queries, int max_candidates, int width, int height);
  // For each query, the index of its corner in `candidates` or -1. The image is the new frame's
  // (stride = its width). The result stays valid until the next call.
  std::span<const std::int32_t> match(std::span<const MatchQuery> queries, std::span<const MatchCandidate> candidates,
                                      const std::uint8_t* image, int stride);
  std::span<const float> costs() const { return {cost_of_query_.data(), assigned_.size()}; }
  const GuidedMatchParams& params() const { return p_; }
  std::size_t hypotheses_last() const { return n_hyp_; }

 private:
  struct Hypothesis {
    float cost;
    std::int32_t query, candidate;
  };
  GuidedMatchParams p_;
  int width_ = 0, height_ = 0, cell_ = 40, cols_ = 1, rows_ = 1;
  std::vector<std::int32_t> cell_start_, cell_next_;  // candidate buckets (head per cell, linked list)
  std::vector<Hypothesis> hyp_;
  std::size_t n_hyp_ = 0;
  std::vector<std::int32_t> assigned_;
  std::vector<float> cost_of_query_;
  std::vector<std::uint8_t> candidate_used_;
};

}  // namespace robot::scene
