// SIFT on real photographs (opencv-doc): features survive rotation and scale, the descriptors
// match the transformed image at the right places, and detect() allocates nothing.
#include "estimation/vision/sift_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/vision/descriptor_matcher.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

namespace {
constexpr const char* kDataDir = "/usr/share/doc/opencv-doc/examples/data/";

vision::ImageF32 to_f32(const cv::Mat& gray) {
  vision::ImageF32 im;
  im.resize(gray.cols, gray.rows);
  for (int y = 0; y < gray.rows; ++y)
    for (int x = 0; x < gray.cols; ++x) im.row(y)[x] = gray.at<std::uint8_t>(y, x) / 255.0F;
  return im;
}

cv::Mat load_small(const char* name, int w, int h) {
  cv::Mat im = cv::imread(std::string(kDataDir) + name, cv::IMREAD_GRAYSCALE);
  if (im.empty()) return im;
  cv::Mat small;
  cv::resize(im, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return small;
}

// Fraction of matches landing within tol_px of where the known warp puts them.
double correct_fraction(std::span<const vision::SiftFeature> a, std::span<const vision::SiftFeature> b,
                        std::span<const vision::DescriptorMatch> m, const cv::Mat& warp, double tol_px) {
  int ok = 0;
  for (const auto& mm : m) {
    const double x = a[mm.a].x, y = a[mm.a].y;
    const double u = warp.at<double>(0, 0) * x + warp.at<double>(0, 1) * y + warp.at<double>(0, 2);
    const double v = warp.at<double>(1, 0) * x + warp.at<double>(1, 1) * y + warp.at<double>(1, 2);
    if (std::hypot(u - b[mm.b].x, v - b[mm.b].y) < tol_px) ++ok;
  }
  return m.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(m.size());
}
}  // namespace

class SiftOnPhotos : public ::testing::TestWithParam<const char*> {};

TEST_P(SiftOnPhotos, MatchesSurviveRotationAndScale) {
  const cv::Mat img = load_small(GetParam(), 176, 144);
  ASSERT_FALSE(img.empty()) << "cannot read opencv-doc's " << GetParam() << " (scripts/dev setup installs opencv-doc)";
  // 20 degrees about the centre and 10 % larger: what a turning, approaching camera sees.
  const cv::Mat warp = cv::getRotationMatrix2D(cv::Point2f(88, 72), 20.0, 1.1);
  cv::Mat warped;
  cv::warpAffine(img, warped, warp, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  vision::SiftDetector d1, d2;
  d1.configure(176, 144);
  d2.configure(176, 144);
  const auto a = d1.detect(to_f32(img));
  const auto b = d2.detect(to_f32(warped));
  EXPECT_GT(a.size(), 50u);
  EXPECT_GT(b.size(), 50u);
  vision::DescriptorMatcher m;
  m.configure(600, 0.6, true);
  const auto matches = m.match(a, b);
  EXPECT_GE(matches.size(), 25u);
  EXPECT_GT(correct_fraction(a, b, matches, warp, 2.0), 0.85);
}

INSTANTIATE_TEST_SUITE_P(OpencvDoc, SiftOnPhotos, ::testing::Values("graf1.png", "box.png", "home.jpg", "baboon.jpg"));

TEST(SiftDetector, SubPixelLocationFollowsAShift) {
  const cv::Mat img = load_small("graf1.png", 176, 144);
  ASSERT_FALSE(img.empty()) << "cannot read opencv-doc's photographs (scripts/dev setup installs opencv-doc)";
  cv::Mat shifted;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << 1, 0, 2.5, 0, 1, -1.25);
  cv::warpAffine(img, shifted, warp, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  vision::SiftDetector d1, d2;
  d1.configure(176, 144);
  d2.configure(176, 144);
  const auto a = d1.detect(to_f32(img));
  const auto b = d2.detect(to_f32(shifted));
  vision::DescriptorMatcher m;
  m.configure(600);
  const auto matches = m.match(a, b);
  ASSERT_GE(matches.size(), 30u);
  // Median displacement error of the matched features: well below a pixel.
  std::vector<double> err;
  for (const auto& mm : matches) err.push_back(std::hypot(b[mm.b].x - a[mm.a].x - 2.5, b[mm.b].y - a[mm.a].y + 1.25));
  std::nth_element(err.begin(), err.begin() + static_cast<std::ptrdiff_t>(err.size() / 2), err.end());
  EXPECT_LT(err[err.size() / 2], 0.3);
}

TEST(SiftDetector, FlatImageHasNoFeaturesAndWrongSizeIsRefused) {
  vision::SiftDetector d;
  d.configure(64, 48);
  vision::ImageF32 flat;
  flat.resize(64, 48);
  EXPECT_TRUE(d.detect(flat).empty());
  vision::ImageF32 other;
  other.resize(32, 32);
  EXPECT_TRUE(d.detect(other).empty());
}

TEST(SiftDetector, DetectAndMatchAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const cv::Mat img = load_small("home.jpg", 176, 144);
  ASSERT_FALSE(img.empty()) << "cannot read opencv-doc's photographs (scripts/dev setup installs opencv-doc)";
  const vision::ImageF32 im = to_f32(img);
  vision::SiftDetector d1, d2;
  d1.configure(176, 144);
  d2.configure(176, 144);
  vision::DescriptorMatcher m;
  m.configure(600);
  const std::uint64_t before = runtime::thread_allocations();
  const auto a = d1.detect(im);
  const auto b = d2.detect(im);
  const auto matches = m.match(a, b);
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
  EXPECT_GT(matches.size(), a.size() * 9 / 10);  // an image against itself
}
