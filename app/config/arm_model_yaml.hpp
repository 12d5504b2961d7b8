#pragma once
// The articulated-tracking arm model as YAML: what `robot sim` records on
// /ground_truth/arms/N/model (so a recording is self-contained) and what `robot track-arm --model`
// reads. Every key is checked like the robot file's (unknown key, range, file, line and key in the
// message).
#include <string>

#include "estimation/articulated_tracking/arm_model.hpp"

namespace robot::app {

// The model as a YAML document (numbers written so they read back bit-identical).
std::string arm_model_to_yaml(const articulated::ArmModel& m);
// Parses a model; `source` names where the text came from in error messages. Throws ConfigError.
articulated::ArmModel arm_model_from_yaml(const std::string& text, const std::string& source);
// Reads a model file (size-limited like every config file). Throws ConfigError.
articulated::ArmModel load_arm_model(const std::string& file);

}  // namespace robot::app
