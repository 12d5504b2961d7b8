#pragma once
// What the ToF odometry needs from a recording, except the images (streamed in a second pass):
// the ToF calibration, IMU samples, wheel readings and ground truth, each in time order.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "app/replay/replay_log.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/wheel_state.hpp"
#include "estimation/tof_odometry/tof_ego_motion.hpp"

namespace robot::app {

struct TofRecording {
  std::string path;
  tof::TofIntrinsics intrinsics;
  bool have_intrinsics = false;
  Eigen::Isometry3d base_to_tof = Eigen::Isometry3d::Identity();
  bool have_tof_mount = false;
  Eigen::Isometry3d base_to_imu = Eigen::Isometry3d::Identity();
  std::vector<hal::ImuSample> imu;
  std::vector<hal::WheelState> wheels;
  std::vector<TruthPose> truth;
  std::uint64_t depth_frames = 0, amplitude_frames = 0, malformed = 0;
  bool truncated = false;
};

// First pass over FILE.mcap. Returns an empty string or what is wrong (naming the file).
std::string load_tof_recording(const std::string& path, TofRecording& out);

// Ground truth at t by linear interpolation (yaw along the shorter arc); false outside the record.
bool truth_at(const std::vector<TruthPose>& truth, std::int64_t t_ns, TruthPose& out);

}  // namespace robot::app
