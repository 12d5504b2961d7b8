#pragma once
// The control loop body: wheel odometry -> waypoint mission (or the steering pipeline's command)
// -> unicycle controller -> safety supervisor -> diff-drive kinematics -> base command. Everything is allocated in the constructor.
// It owns the operator reset: a rising edge of the reset button or of the enable switch, or an
// external request (`robot reset`, SIGUSR1) asks the drives to clear their latched faults and the
// supervisor to clear its latch, each only if its cause has gone (tried for a second, then refused).
// The motor-enable output is off while the e-stop is pressed, a latch holds or the enable switch
// is off, and comes back only after the reset.
#include <atomic>
#include <cstdint>

#include "app/config/robot_config.hpp"
#include "app/robotd/loop_messages.hpp"
#include "app/robotd/steering.hpp"
#include "app/runtime/loop_body.hpp"
#include "control/diff_drive_kinematics.hpp"
#include "control/safety_supervisor.hpp"
#include "control/unicycle_controller.hpp"
#include "control/waypoint_mission.hpp"
#include "control/wheel_odometry.hpp"
#include "drivers/hal/base_command.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::app {

class ControlLoop final : public runtime::LoopBody {
 public:
  ControlLoop(const RobotConfig& cfg, hal::Mailbox<hal::WheelState>& wheels_in,
              hal::Mailbox<hal::BaseCommand>& commands_out, hal::Mailbox<ControlSnapshot>& snapshot_out,
              hal::DigitalInputDevice* inputs, const std::atomic<std::uint32_t>* external_resets = nullptr,
              SteeringClaim* steering = nullptr, ClaimedMailbox<control::ObstacleAhead>* obstacles = nullptr);
  // Start-up, once the pipelines are built: a pipeline feeds the obstacle stop.
  void enable_obstacle_stop();
  void step(hal::timestamp_ns now) noexcept override;

  const control::WheelOdometry& odometry() const { return odometry_; }
  const control::SafetySupervisor& safety() const { return safety_; }
  // Also queue every snapshot here (for the recorder); start-up only.
  void set_recording_feed(hal::SpscQueue<ControlSnapshot, 512>* q) { feed_ = q; }

 private:
  void handle_resets(hal::timestamp_ns now, bool line_request) noexcept;
  void drive_motor_enable(bool latched) noexcept;
  control::BodyVelocity steer(hal::timestamp_ns now, bool stale) noexcept;
  double period_s_;
  hal::duration_ns wheel_timeout_ns_;
  hal::Mailbox<hal::WheelState>& wheels_in_;
  hal::Mailbox<hal::BaseCommand>& commands_out_;
  hal::Mailbox<ControlSnapshot>& snapshot_out_;
  hal::DigitalInputDevice* inputs_;
  const std::atomic<std::uint32_t>* external_resets_;

  control::DiffDriveKinematics kinematics_;
  control::WheelOdometry odometry_;
  control::WaypointMission mission_;
  control::UnicycleController controller_;
  control::SafetySupervisor safety_;

  hal::WheelState wheel_{};
  hal::timestamp_ns last_wheel_ns_ = -1;
  bool wheel_fault_ = false;
  bool estop_ = false;
  bool enable_switch_ = true, last_enable_switch_ = true, last_reset_button_ = false;
  hal::DigitalInputs inputs_read_{};  // this cycle's reading, as the recording keeps it
  bool inputs_read_ok_ = false;
  std::uint32_t external_seen_ = 0, external_done_ = 0, external_pending_ = 0;
  std::uint32_t fault_reset_seq_ = 0;
  bool reset_pending_ = false;
  hal::timestamp_ns reset_deadline_ = 0;
  std::uint64_t resets_requested_ = 0, resets_accepted_ = 0, resets_refused_ = 0;
  const char* last_refusal_ = "";
  bool motor_enable_ = false, motor_enable_known_ = false;
  std::uint64_t motor_enable_drops_ = 0;
  hal::timestamp_ns estop_press_ns_ = -1;
  double estop_to_standstill_s_ = -1, estop_speed_mps_ = 0;
  std::uint32_t seq_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t wheel_timeouts_ = 0;
  bool wheel_stale_ = true;
  bool feedback_lost_ = false;  // stale beyond kFeedbackLost: a drive fault (latched)
  hal::timestamp_ns mission_done_ns_ = 0;
  hal::SpscQueue<ControlSnapshot, 512>* feed_ = nullptr;

  // Steering by a pipeline (when one claimed it at start-up).
  SteeringClaim* steering_;
  hal::duration_ns steering_timeout_ns_;
  SteeringCommand steering_cmd_{};
  bool steering_fresh_ = false;
  std::uint64_t steering_timeouts_ = 0, steering_rejected_ = 0;
  ClaimedMailbox<control::ObstacleAhead>* obstacles_;
  control::SafetyLimits safety_limits_;
};

}  // namespace robot::app
