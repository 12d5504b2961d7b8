// Real data: the reconstruction on the KITTI sample (../shared/data/kitti_seq_a), its poses with
// 2 % noise as the odometry. The depths of the features nearer than 20 m, after five filter
// updates, agree with what the rectified stereo pair says at the same pixels (median relative
// error at most 10 %); and a constant-depth start, without the multi-baseline search, does worse.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "app/reconstruct/kitti_sequence.hpp"

#include "tests/support/shared_data.hpp"

namespace robot::app {
namespace {

std::string data_dir() { return test::kitti_seq_a_dir(); }

TEST(KittiReconstruction, DepthsAgreeWithTheStereoPair) {
  const std::string d = data_dir();
  if (const std::string missing = test::kitti_seq_a_missing(); !missing.empty()) GTEST_SKIP() << missing;
  KittiRunResult r;
  const std::string err = run_kitti_sequence(d + "/image_0", d + "/poses.txt", d + "/calib.txt", KittiRunOptions{}, r);
  ASSERT_TRUE(err.empty()) << err;
  std::printf("frames %d, comparisons %zu, median relative depth error %.3f, tracked %d per frame\n", r.frames,
              r.relative_depth_errors.size(), r.median_relative_depth_error, r.mean_tracked);
  EXPECT_EQ(r.frames, 51);
  EXPECT_GE(r.relative_depth_errors.size(), 50u);
  EXPECT_LE(r.median_relative_depth_error, 0.10);
  KittiRunOptions constant;
  constant.multi_baseline = false;
  KittiRunResult c;
  ASSERT_TRUE(run_kitti_sequence(d + "/image_0", d + "/poses.txt", d + "/calib.txt", constant, c).empty());
  std::printf("constant 10 m start: comparisons %zu, median relative depth error %.3f\n", c.relative_depth_errors.size(),
              c.median_relative_depth_error);
  EXPECT_GT(c.median_relative_depth_error, r.median_relative_depth_error);
}

TEST(KittiReconstruction, MissingInputsAreNamed) {
  KittiRunResult r;
  const std::string err = run_kitti_sequence("/nonexistent/images", "/nonexistent/poses.txt", "/nonexistent/calib.txt", {}, r);
  EXPECT_NE(err.find("/nonexistent/calib.txt"), std::string::npos) << err;
}

}  // namespace
}  // namespace robot::app
