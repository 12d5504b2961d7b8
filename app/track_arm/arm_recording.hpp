#pragma once
// What `robot track-arm` reads from a recording: the arm's model (/ground_truth/arms/N/model, or a
// model file), its true joint angles at each frame (/ground_truth/arms/N/joints) and the mono
// camera's images (/camera/mono/image), visited in order.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "estimation/articulated_tracking/arm_model.hpp"

namespace robot::app {

struct ArmTruthSample {
  std::int64_t t_ns = 0;
  std::vector<double> q_rad;
};

struct ArmRecording {
  articulated::ArmModel model;
  bool has_model = false;
  std::vector<ArmTruthSample> truth;  // in time order
  std::uint64_t images = 0;
  int arms_recorded = 0;              // how many arms the recording has joint angles for
};

// Reads the model and truth of arm `arm` and counts the images. Empty string or what is wrong
// (naming the file); a model file given by the caller replaces the recorded model.
std::string load_arm_recording(const std::string& path, int arm, const std::string& model_file, ArmRecording& out);

// Calls `frame` with each mono image (8-bit grey, stride) in file order. Empty string or the error.
std::string for_each_mono_image(const std::string& path,
                                const std::function<void(std::int64_t t_ns, const std::uint8_t* px, int w, int h, int stride)>& frame);

// The true joint angles at t (linear between the samples around it). False outside the samples.
bool truth_at(const std::vector<ArmTruthSample>& truth, std::int64_t t_ns, std::vector<double>& q);

}  // namespace robot::app
