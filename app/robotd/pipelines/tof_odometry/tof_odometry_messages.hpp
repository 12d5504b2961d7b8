#pragma once
// What the ToF odometry loops hand to each other and to the recorder: plain records in lock-free
// queues (DESIGN.md section 3).
#include <cstdint>

#include "app/robotd/loop_messages.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "estimation/tof_odometry/tof_ego_motion.hpp"
#include "estimation/tof_odometry/tof_odometry.hpp"

namespace robot::app {

// The fused odom -> base_link estimate at one instant.
struct FusedOdometry {
  std::int64_t timestamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double vx_mps = 0, vy_mps = 0, omega_radps = 0;
  double cov_xy_yaw[9] = {};
  double camera_x_m = 0, camera_y_m = 0, camera_yaw_rad = 0;  // the camera-only track
  tof::TofOdometryCounters counters;
  bool initialised = false;
};

using MotionQueue = hal::SpscQueue<tof::PlanarMotion, 64>;
using FusedQueue = hal::SpscQueue<FusedOdometry, 256>;

}  // namespace robot::app
