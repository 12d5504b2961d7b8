#pragma once
#include <cmath>
#include <numbers>

namespace robot::control {

// Planar pose of base_link in odom/world (REP-103: x forward, y left, yaw counter-clockwise).
struct Pose2d {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
};

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - std::numbers::pi;
}

inline double distance(double x0, double y0, double x1, double y1) { return std::hypot(x1 - x0, y1 - y0); }

}  // namespace robot::control
