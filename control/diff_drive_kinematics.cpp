#include "control/diff_drive_kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace robot::control {

bool DiffDriveKinematics::saturate(WheelRates& w) const {
  const double peak = std::max(std::abs(w.left_radps), std::abs(w.right_radps));
  if (peak <= max_rate_ || peak == 0.0) return false;
  const double s = max_rate_ / peak;
  w.left_radps *= s;
  w.right_radps *= s;
  return true;
}

}  // namespace robot::control
