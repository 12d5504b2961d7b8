// The stereo rectification against two independent references: OpenCV's initUndistortRectifyMap
// for the same raw camera (the map itself), and a scene rendered both into the distorted, rotated
// raw image and straight into the ideal rectified image (the resampled result).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <cstdio>

#include "drivers/dc1394/rectification_map.hpp"
#include "drivers/dc1394/test/rendered_pair.hpp"

using namespace robot;
using drivers::dc1394::RectificationMap;

namespace {

double mean_abs_error(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& ideal, int w, int h, int margin,
                      double* valid_fraction = nullptr) {
  double sum = 0;
  int n = 0, total = 0;
  for (int v = margin; v < h - margin; ++v)
    for (int u = margin; u < w - margin; ++u) {
      ++total;
      const std::size_t i = static_cast<std::size_t>(v * w + u);
      if (a[i] == 0) continue;  // outside the raw image
      sum += std::abs(static_cast<int>(a[i]) - static_cast<int>(ideal[i]));
      ++n;
    }
  if (valid_fraction) *valid_fraction = total ? static_cast<double>(n) / total : 0;
  return n ? sum / n : 1e9;
}

}  // namespace

TEST(Rectification, MapEqualsOpenCvsUndistortRectifyMap) {
  const test::PairCalibration pc = test::bumblebee_like_pair();
  for (const drivers::dc1394::RawCameraCalibration* cam : {&pc.left, &pc.right}) {
    const cv::Matx33d K(cam->fx, 0, cam->cx, 0, cam->fy, cam->cy, 0, 0, 1);
    const cv::Vec<double, 5> D(cam->distortion[0], cam->distortion[1], cam->distortion[2], cam->distortion[3],
                               cam->distortion[4]);
    const auto& r = cam->rectify_rotation;
    const cv::Matx33d R(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
    const cv::Matx33d P(pc.rect.fx, 0, pc.rect.cx, 0, pc.rect.fy, pc.rect.cy, 0, 0, 1);
    cv::Mat mx, my;
    cv::initUndistortRectifyMap(K, D, R, P, cv::Size(pc.rect.width, pc.rect.height), CV_32FC1, mx, my);
    double worst = 0;
    for (int v = 0; v < pc.rect.height; ++v)
      for (int u = 0; u < pc.rect.width; ++u) {
        double x = 0, y = 0;
        ASSERT_TRUE(RectificationMap::source_of(*cam, pc.rect, u, v, x, y));
        worst = std::max({worst, std::abs(x - mx.at<float>(v, u)), std::abs(y - my.at<float>(v, u))});
      }
    std::printf("largest difference to OpenCV's map: %.2e px\n", worst);
    EXPECT_LT(worst, 2e-3);
  }
}

TEST(Rectification, RectifiedImageReproducesTheIdealRendering) {
  const test::PairCalibration pc = test::bumblebee_like_pair();
  const std::vector<std::uint8_t> ideal = test::render_ideal(pc.rect);
  for (const drivers::dc1394::RawCameraCalibration* cam : {&pc.left, &pc.right}) {
    const std::vector<std::uint8_t> raw = test::render_raw(*cam, pc.raw_width, pc.raw_height);
    RectificationMap map;
    ASSERT_TRUE(map.build(*cam, pc.raw_width, pc.raw_height, pc.rect));
    std::vector<std::uint8_t> out(ideal.size());
    map.apply(raw.data(), pc.raw_width, out.data(), pc.rect.width);
    double valid = 0;
    const double err = mean_abs_error(out, ideal, pc.rect.width, pc.rect.height, 2, &valid);
    // Without rectification: the raw image's centre window, placed where the rectified one is.
    std::vector<std::uint8_t> unrectified(ideal.size());
    const int dx = (pc.raw_width - pc.rect.width) / 2, dy = (pc.raw_height - pc.rect.height) / 2;
    for (int v = 0; v < pc.rect.height; ++v)
      for (int u = 0; u < pc.rect.width; ++u)
        unrectified[static_cast<std::size_t>(v * pc.rect.width + u)] =
            std::max<std::uint8_t>(1, raw[static_cast<std::size_t>((v + dy) * pc.raw_width + u + dx)]);
    const double raw_err = mean_abs_error(unrectified, ideal, pc.rect.width, pc.rect.height, 2);
    std::printf("mean |rectified - ideal| %.2f grey levels over %.0f %% of the image; unrectified %.1f\n", err,
                100 * valid, raw_err);
    EXPECT_GT(valid, 0.95);
    EXPECT_LT(err, 2.5);
    EXPECT_GT(raw_err, std::max(5.0, 10 * err));  // skipping the rectification shows
  }
}
