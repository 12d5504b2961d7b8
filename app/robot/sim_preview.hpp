#pragma once
#include <string>

#include "app/robotd/robot_system.hpp"

namespace robot::app {

// Runs the scenario for `seconds` in lockstep and writes a contact sheet to `png_path`: a few
// frames of each camera, a ToF depth and amplitude pair, and the top-down map with the robot's
// path. Returns an empty string or what went wrong.
std::string write_sim_preview(RobotSystem& sys, double seconds, const std::string& png_path);

}  // namespace robot::app
