// Real data: teach on the KITTI sample's left camera (../shared/data/kitti_seq_a/image_0), repeat
// on the right camera (image_1, 0.54 m to the side, the same instants): every frame of the repeat
// is localised between the key images taught from the frames around it.
#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>

#include <filesystem>

#include "app/path_following/path_following_commands.hpp"

#include "tests/support/shared_data.hpp"

namespace robot::app {
namespace {

std::string data_dir() { return test::kitti_seq_a_dir(); }

TEST(KittiTeachRepeat, RightCameraLocalisedBetweenTheRightKeyImages) {
  const std::string d = data_dir();
  if (const std::string missing = test::kitti_seq_a_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const std::string map_dir = (std::filesystem::temp_directory_path() / ("kitti_map_" + std::to_string(::getpid()))).string();
  TeachRun t;
  bool input_error = false;
  ASSERT_EQ(run_teach(d + "/image_0", d + "/calib.txt", 0, map_dir, t, input_error), "");
  std::printf("teach: %d frames, %zu key images, %zu points, %d failed segments\n", t.frames, t.map.keys.size(), t.segment_points,
              t.failed_segments);
  EXPECT_EQ(t.frames, 51);
  EXPECT_GE(t.map.keys.size(), 8u);
  EXPECT_EQ(t.failed_segments, 0);
  EXPECT_EQ(t.map.keys.front().frame_index, 0);
  EXPECT_EQ(t.map.keys.back().frame_index, 50);
  RepeatRun r;
  ASSERT_EQ(run_repeat(d + "/image_1", map_dir, -1, r), "");
  ASSERT_EQ(r.per_frame.size(), 51u);
  int between = 0;
  for (const RepeatFrame& f : r.per_frame) {
    const bool ok = f.localised && f.prev_frame <= f.frame && f.frame <= f.next_frame;
    between += ok ? 1 : 0;
    EXPECT_TRUE(ok) << "frame " << f.frame << " (" << f.state << "): between key frames " << f.prev_frame << " and " << f.next_frame
                    << ", progress " << f.progress << ", " << f.inliers << " inliers";
  }
  std::printf("repeat on the right camera: %d of 51 frames between the right key images, %.0f points tracked per frame\n", between,
              r.mean_tracked_points);
  EXPECT_GT(r.mean_tracked_points, 30);
  std::filesystem::remove_all(map_dir);
}

}  // namespace
}  // namespace robot::app
