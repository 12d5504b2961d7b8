#pragma once
// Records handed between robotd's loops through mailboxes.
#include <cstdint>

#include "control/pose2d.hpp"
#include "control/safety_supervisor.hpp"
#include "drivers/hal/digital_inputs.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "drivers/hal/time.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::app {

// What the device loops hand to the pipelines and the recorder, one queue per consumer.
using ImuQueue = hal::SpscQueue<hal::ImuSample, 512>;
using WheelFeedQueue = hal::SpscQueue<hal::WheelState, 256>;

// What the control loop did this cycle, for the housekeeping loop (status, recording, report).
struct ControlSnapshot {
  std::int64_t timestamp_ns = 0;  // robot monotonic clock, ns
  std::uint64_t cycle = 0;
  control::Pose2d odom_pose;
  double odom_linear_mps = 0;
  double odom_angular_radps = 0;
  double odom_distance_m = 0;
  double odom_position_sigma_m = 0;  // sqrt of the larger eigenvalue of the x/y covariance
  bool odom_healthy = false;
  double commanded_linear_mps = 0;   // after the safety supervisor
  double commanded_angular_radps = 0;
  control::SafetyState safety_state = control::SafetyState::CommandTimeout;
  control::SafetyCounters safety;
  std::uint32_t waypoint_index = 0;
  std::uint32_t waypoints_total = 0;
  bool mission_done = false;
  hal::timestamp_ns mission_done_ns = 0;
  // A pipeline's steering (when one steers): its command arriving in time, timeouts, rejected ones.
  bool steering_fresh = false;
  std::uint64_t steering_timeouts = 0, steering_rejected = 0;
  std::uint64_t wheel_feedback_timeouts = 0;
  std::uint64_t odometry_rejected_steps = 0;
  // Operator resets (reset input, `robot reset`, SIGUSR1) and the motor-enable output.
  std::uint64_t resets_requested = 0, resets_accepted = 0, resets_refused = 0;
  const char* last_reset_refusal = "";  // why the last refused reset was refused (a literal)
  std::uint32_t external_resets_done = 0;  // the external request count the loop has finished with
  bool motor_enable = false;
  std::uint64_t motor_enable_drops = 0;
  bool enable_switch = true;
  double estop_to_standstill_s = -1;  // the last e-stop press to both wheels still (encoders); -1: none
  double estop_speed_mps = 0;         // the odometry's speed at that press
  // The safety inputs this cycle read (for the recording, which a replay feeds back to the loop).
  bool inputs_present = false;  // the robot has safety inputs
  bool inputs_read_ok = false;  // the read succeeded (a failure counts as a pressed e-stop)
  hal::DigitalInputs inputs;
};

}  // namespace robot::app
