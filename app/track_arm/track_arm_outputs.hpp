#pragma once
// What `robot track-arm` draws: each frame annotated with the predicted and measured features and
// their 2-sigma ellipses, and a plot of every state with its +-2 sigma band beside the truth.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "estimation/articulated_tracking/articulated_tracker.hpp"

namespace robot::app {

struct TrackedFrame {
  double t_s = 0;
  std::vector<double> q_rad, q_sigma_rad, truth_rad;
  std::vector<double> length_m, length_sigma_m, length_truth_m;  // unknown lengths only
  int visible = 0, self_occluded = 0, occluded = 0, used = 0;
};

// Writes DIR/frame_NNNN.png. Returns an empty string or the error.
std::string write_annotated_frame(const std::string& path, const std::uint8_t* image, int width, int height, int stride,
                                  std::span<const articulated::FeatureObservation> obs, const std::string& caption);
// The state plot. Returns an empty string or the error.
std::string write_state_plot(const std::string& path, const std::vector<TrackedFrame>& frames, const std::string& title);

}  // namespace robot::app
