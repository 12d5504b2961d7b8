#pragma once
// `robot tof-odometry`: the ToF odometry over a recording, in time order (IMU and wheel samples up
// to each frame's time, then the frame), measured against the recorded ground truth.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "app/tof/tof_recording.hpp"
#include "estimation/tof_odometry/tof_odometry.hpp"

namespace robot::app {

struct TofRunOptions {
  bool use_wheels = true;
  bool use_camera = true;  // false: the filter on the IMU (and wheels) alone, for comparison
  double wheel_radius_m = 0.1, wheel_separation_m = 0.45;
};

struct TrackPoint {
  std::int64_t t_ns = 0;
  tof::PlanarPose truth, camera, fused;
  tof::PlanarPose imu_camera, imu_wheels;  // the filter without wheels (the method's fusion), without camera
  Eigen::Matrix3d fused_cov = Eigen::Matrix3d::Zero();
  bool registration_valid = false;
  // The frame's registration, for diagnostics.
  bool has_previous = false;
  int status = 0, features = 0, matches = 0, pairs = 0, inliers = 0;
  double rms_m = 0, dx_m = 0, dy_m = 0, dyaw_rad = 0;
};

struct TrackMetrics {
  double ate_m = 0;            // RMS position error over the frames (both tracks start at the true start pose)
  double final_error_m = 0;
  double yaw_error_deg = 0;    // at the end of the run
  double yaw_rms_deg = 0;
  double max_error_m = 0;
};

struct TofRunResult {
  std::vector<TrackPoint> track;
  tof::TofOdometryCounters counters;
  TrackMetrics camera_only, fused, imu_camera, imu_wheels;
  double ms_per_frame_median = 0, ms_per_frame_mean = 0, ms_per_frame_p95 = 0;
  double duration_s = 0;
  double fused_final_sigma_m = 0;
  std::uint64_t malformed_frames = 0;
};

// Runs the pipeline; returns an empty string or what is wrong with the file.
std::string run_tof_odometry(const TofRecording& rec, const TofRunOptions& opt, TofRunResult& out);
std::string tof_run_json(const TofRecording& rec, const TofRunResult& r);
// One line per frame: the registration against ground truth's motion over the same interval.
bool write_frames_csv(const std::string& path, const TofRunResult& r, std::string* error);
// t x y z qx qy qz qw per frame (fused track).
bool write_tum(const std::string& path, const TofRunResult& r, std::string* error);

}  // namespace robot::app
