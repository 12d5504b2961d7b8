#pragma once
// Replays a recording through robotd's own base I/O and control loops on the lockstep clock and
// measures the wheel odometry against the recorded ground truth.
#include <cstdint>
#include <string>

#include "app/config/robot_config.hpp"
#include "app/replay/replay_log.hpp"

namespace robot::app {

struct ReplayResult {
  double duration_s = 0;
  std::uint64_t wheel_samples = 0, imu_samples = 0, images = 0, readings_used = 0, readings_skipped = 0;
  double odometry_distance_m = 0;
  double odometry_final_error_m = -1;  // < 0: no ground truth in the recording
  double odometry_ate_m = -1;          // RMS position error over the ground-truth samples
  double final_x_m = 0, final_y_m = 0, final_yaw_rad = 0;
  std::uint64_t control_allocations_after_warmup = 0;
  bool truncated = false;
};

ReplayResult replay(const RobotConfig& cfg, const ReplayLog& log);
std::string replay_json(const ReplayLog& log, const ReplayResult& r);

}  // namespace robot::app
