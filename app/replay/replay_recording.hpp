#pragma once
// A recording opened for replay through robotd's own loops: the streams ReplayLog decodes (wheels,
// IMU, ground truth), the ToF frames left in the mapped file until a device hands them out, the
// calibration channels, and what robotd said it ran (/robotd/run_info). The file stays mapped for
// the replay's lifetime.
#include <cstdint>
#include <climits>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/replay/replay_log.hpp"

namespace robot::app {

// A recorded pose (position and unit quaternion) as a rigid transform.
Eigen::Isometry3d isometry_of(const recording::Pose3& p);

struct RecordedImage {
  std::int64_t timestamp_ns = 0;
  const std::uint8_t* message = nullptr;  // the CDR message, in the mapping
  std::size_t size = 0;
};

struct RecordedTofFrame {
  RecordedImage depth, amplitude;
};

struct RecordedStereoFrame {
  RecordedImage left, right;  // the two images of one exposure (same stamp)
};

struct RecordedCalibration {
  bool have = false;
  recording::CameraInfo info;
  Eigen::Isometry3d base_to_optical = Eigen::Isometry3d::Identity();
};

class ReplayRecording {
 public:
  // Empty string or what is wrong with the file (naming it).
  std::string open(const std::string& path);

  const ReplayLog& log() const { return log_; }
  const std::vector<RecordedTofFrame>& tof_frames() const { return tof_; }
  const RecordedCalibration& tof_calibration() const { return tof_cal_; }
  // The mono and forward cameras' frames (sensor_msgs/Image, left in the mapping), in time order.
  const std::vector<RecordedImage>& mono_frames() const { return mono_; }
  const std::vector<RecordedImage>& forward_frames() const { return forward_; }
  const RecordedCalibration& mono_calibration() const { return mono_cal_; }
  // The stereo pairs (/stereo/left/image and /stereo/right/image of one stamp), in time order.
  const std::vector<RecordedStereoFrame>& stereo_frames() const { return stereo_; }
  bool has_imu_mount() const { return have_imu_mount_; }
  const Eigen::Isometry3d& base_to_imu() const { return base_to_imu_; }
  bool has_run_info() const { return have_run_info_; }
  const recording::RunInfo& run_info() const { return run_info_; }
  bool has_topic(const std::string& topic) const { return topics_.count(topic) != 0; }
  const std::string& path() const { return log_.path; }
  // The last message's log time: where the recorded run ended.
  std::int64_t end_ns() const { return end_ns_; }
  // Where a replay's clock starts: the first data message's log time, down to a whole second. A
  // lockstep simulation's recording starts at 0, so its replay runs on the very same instants; a
  // robot's (or a real-time run's) is stamped on the monotonic clock, seconds since boot, which a
  // replay from 0 would first idle through (on the wall clock with --realtime: for hours).
  std::int64_t time_origin_ns() const {
    const std::int64_t first = start_ns_ == INT64_MAX ? 0 : start_ns_;
    return first - first % 1'000'000'000;
  }

 private:
  recording::McapReader reader_;
  ReplayLog log_;
  std::vector<RecordedTofFrame> tof_;
  RecordedCalibration tof_cal_;
  std::vector<RecordedImage> mono_, forward_;
  std::vector<RecordedStereoFrame> stereo_;
  RecordedCalibration mono_cal_;
  Eigen::Isometry3d base_to_imu_ = Eigen::Isometry3d::Identity();
  bool have_imu_mount_ = false;
  recording::RunInfo run_info_;
  bool have_run_info_ = false;
  std::int64_t end_ns_ = 0;
  std::int64_t start_ns_ = INT64_MAX;
  std::set<std::string> topics_;
};

}  // namespace robot::app
