#pragma once
// The last gate before the drives: clamps commands to the robot's limits, stops on a stale command,
// slows and stops for an obstacle ahead (obstacle_guard.hpp), and stops and latches on e-stop or a
// drive fault until an explicit reset with the cause cleared.
#include <cstdint>

#include "control/diff_drive_kinematics.hpp"
#include "control/obstacle_guard.hpp"
#include "drivers/hal/time.hpp"

namespace robot::control {

struct SafetyLimits {
  double max_speed_mps = 1.0;
  double max_reverse_speed_mps = 1.0;  // backing up is blind with a forward camera: robots set it lower
  double max_yaw_rate_radps = 2.0;
  double command_timeout_s = 0.3;
  ObstacleStopParams obstacle;
};

enum class SafetyState : std::uint8_t { Ok, CommandTimeout, EStopLatched, DriveFaultLatched };

constexpr const char* to_string(SafetyState s) {
  switch (s) {
    case SafetyState::Ok: return "ok";
    case SafetyState::CommandTimeout: return "command_timeout";
    case SafetyState::EStopLatched: return "estop_latched";
    case SafetyState::DriveFaultLatched: return "drive_fault_latched";
  }
  return "unknown";
}

struct SafetyOutput {
  BodyVelocity command;
  bool enable = false;  // false: drives go to quick stop
  SafetyState state = SafetyState::CommandTimeout;
  bool clamped = false;
  bool obstacle_limited = false;  // forward speed held down by the obstacle stop
  ObstacleGuardState obstacle;
};

struct SafetyCounters {
  std::uint64_t timeouts = 0;
  std::uint64_t estops = 0;
  std::uint64_t drive_faults = 0;
  std::uint64_t clamped = 0;
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t obstacle_stops = 0;            // times the obstacle stop brought a forward command to zero
  std::uint64_t obstacle_limited_cycles = 0;   // cycles with the forward speed capped by it
  std::uint64_t obstacle_blind_cycles = 0;     // cycles capped because no fresh healthy report came
  double obstacle_min_clearance_m = 1e9;       // the nearest obstacle reported while driving forward
};

class SafetySupervisor {
 public:
  void configure(const SafetyLimits& l) { limits_ = l; obstacle_.configure(l.obstacle); reset(); }
  void reset();
  void on_command(const BodyVelocity& cmd, hal::timestamp_ns stamp);
  // The nearest obstacle ahead, from an estimator (only with limits.obstacle.enabled).
  void on_obstacle(const ObstacleAhead& r) { obstacle_.on_report(r); }
  SafetyOutput step(hal::timestamp_ns now, bool estop_pressed, bool drive_fault);
  // Clears a latch; succeeds only once the cause (pressed e-stop, faulted drive) has gone.
  bool request_reset(bool estop_pressed, bool drive_fault);

  SafetyState state() const { return state_; }
  const SafetyCounters& counters() const { return counters_; }

 private:
  SafetyLimits limits_;
  BodyVelocity cmd_;
  hal::timestamp_ns cmd_stamp_ = 0;
  bool have_cmd_ = false;
  SafetyState state_ = SafetyState::CommandTimeout;
  SafetyCounters counters_;
  ObstacleGuard obstacle_;
  bool obstacle_stopped_ = false;
};

}  // namespace robot::control
