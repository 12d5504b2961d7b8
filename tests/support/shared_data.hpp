#pragma once
// The team's real data (cmake/SharedData.cmake: ../shared/data beside the checkout or its origin).
// It is not something scripts/dev setup can install, so a real-data test without it is skipped with
// the path it looked in — visible in ctest's output — rather than failing on a machine without it.
#include <filesystem>
#include <string>

namespace robot::test {

inline std::string kitti_seq_a_dir() { return std::string(ROBOT_SHARED_DATA_DIR) + "/kitti_seq_a"; }

// Empty when the KITTI sample is there, else what is missing.
inline std::string kitti_seq_a_missing() {
  const std::string d = kitti_seq_a_dir();
  for (const char* part : {"image_0", "image_1", "calib.txt"})
    if (!std::filesystem::exists(d + "/" + part)) return "needs " + d + "/" + part + " (the team's shared data, not installed by scripts/dev)";
  return {};
}

}  // namespace robot::test
