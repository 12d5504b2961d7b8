#pragma once
// Ground truth for the rectification tests: a smooth, non-periodic intensity defined on the
// rectified frame's normalised image plane, rendered (a) straight into the ideal rectified image
// and (b) into a raw camera's distorted, rotated image, each raw pixel's ray found with OpenCV's
// undistortPoints (an independent implementation of the inverse of the raw camera's model). A
// correct rectification of (b) reproduces (a) up to interpolation error.
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "drivers/dc1394/dc1394_params.hpp"

namespace robot::test {

inline double scene_intensity(double a, double b) {
  return 128 + 55 * std::sin(a * 23.0 + 0.3) * std::cos(b * 17.0) + 35 * std::sin((a - 0.7 * b) * 7.0) +
         20 * std::cos(a * b * 30.0);
}

inline std::vector<std::uint8_t> render_ideal(const drivers::dc1394::RectifiedCamera& r) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(r.width * r.height));
  for (int v = 0; v < r.height; ++v)
    for (int u = 0; u < r.width; ++u)
      img[static_cast<std::size_t>(v * r.width + u)] = static_cast<std::uint8_t>(
          std::lround(std::clamp(scene_intensity((u - r.cx) / r.fx, (v - r.cy) / r.fy), 0.0, 255.0)));
  return img;
}

inline std::vector<std::uint8_t> render_raw(const drivers::dc1394::RawCameraCalibration& c, int w, int h) {
  std::vector<cv::Point2f> px;
  px.reserve(static_cast<std::size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px.emplace_back(static_cast<float>(x), static_cast<float>(y));
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec<double, 5> D(c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3], c.distortion[4]);
  std::vector<cv::Point2f> norm;
  cv::undistortPoints(px, norm, K, D);
  const auto& R = c.rectify_rotation;
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h));
  for (std::size_t i = 0; i < norm.size(); ++i) {
    const double x = norm[i].x, y = norm[i].y;
    const double X = R[0] * x + R[1] * y + R[2], Y = R[3] * x + R[4] * y + R[5], Z = R[6] * x + R[7] * y + R[8];
    img[i] = static_cast<std::uint8_t>(std::lround(std::clamp(scene_intensity(X / Z, Y / Z), 0.0, 255.0)));
  }
  return img;
}

// A rotation about an axis (Rodrigues), row-major.
inline std::array<double, 9> rotation(double rx, double ry, double rz) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(rx, ry, rz), R);
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
}

// A Bumblebee2-like pair: 320 x 240 raw cameras with their own intrinsics, distortion and
// rectifying rotations, rectified into one common pinhole.
struct PairCalibration {
  drivers::dc1394::RawCameraCalibration left, right;
  drivers::dc1394::RectifiedCamera rect;
  int raw_width = 320, raw_height = 240;
};

inline PairCalibration bumblebee_like_pair() {
  PairCalibration p;
  p.left = {262.0, 261.0, 163.5, 118.0, {-0.32, 0.12, 0.0011, -0.0007, -0.02}, rotation(0.012, -0.025, 0.008)};
  p.right = {259.0, 258.5, 157.0, 122.5, {-0.30, 0.10, -0.0009, 0.0012, -0.015}, rotation(-0.010, -0.018, -0.011)};
  p.rect = {300, 220, 240.0, 240.0, 150.0, 110.0};
  return p;
}

}  // namespace robot::test
