#pragma once
#include <string>

#include "app/tof/tof_odometry_run.hpp"

namespace robot::app {

// Top view of a ToF odometry run, like the method's figure: ground truth, the camera-only track,
// the fused track with its position covariance ellipses, and where registrations were invalid.
bool write_tof_plot(const std::string& path, const std::string& title, const TofRunResult& r, std::string* error);

}  // namespace robot::app
