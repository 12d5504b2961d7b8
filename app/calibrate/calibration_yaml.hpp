#pragma once
// The calibration written as the robot file's sensors section: the keys robotd reads today
// (width_px, height_px, hfov_deg, distortion_k1_k2_p1_p2_k3, and baseline_m for a pair), with the
// full pixel intrinsics and the errors in comments beside them.
#include <string>

#include "app/calibrate/chessboard_calibration.hpp"

namespace robot::app::calibrate {

std::string mono_yaml(const std::string& role, const Intrinsics& in, const BoardSpec& board);
std::string stereo_yaml(const std::string& role, const StereoResult& st, const BoardSpec& board);

}  // namespace robot::app::calibrate
