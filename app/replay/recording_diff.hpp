#pragma once
// Two recordings compared channel by channel (robot diff): the messages of a topic matched in
// order, the first that differs, and for poses (nav_msgs/Odometry, geometry_msgs/PoseStamped) how
// far apart the two estimates come — so a change to an estimator shows its effect on a drive.
#include <cstdint>
#include <string>
#include <vector>

namespace robot::app {

struct PlanarSample {
  std::int64_t timestamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

struct ChannelDiff {
  std::string topic;
  std::string schema;
  std::uint64_t messages_a = 0, messages_b = 0;
  std::uint64_t differing = 0;            // of the pairs matched in order, those whose bytes differ
  std::int64_t first_difference = -1;     // index of the first differing pair (or of the count mismatch)
  std::int64_t first_difference_ns = -1;  // its log time in A
  bool is_pose = false;
  double max_position_difference_m = 0, max_yaw_difference_rad = 0;  // poses only
  std::vector<PlanarSample> track_a, track_b;                        // poses only
  bool identical() const { return messages_a == messages_b && differing == 0; }
};

struct RecordingDiff {
  std::vector<ChannelDiff> common;                  // topics in both, in A's order
  std::vector<std::string> only_in_a, only_in_b;
  bool identical() const;
};

// Empty string or what is wrong with either file (naming it).
std::string diff_recordings(const std::string& a, const std::string& b, RecordingDiff& out);

}  // namespace robot::app
