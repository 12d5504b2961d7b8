#pragma once
// The third device provider (beside the simulated world and the drivers): a recording's wheels,
// IMU, ToF camera, grey cameras and stereo head as HAL devices on the lockstep clock, and its ground truth published as the
// simulator would have. Calibration: the robot file the run used when the recording names a
// simulated run (exactly what the live pipelines used), else the recording's calibration channels.
#include <memory>
#include <string>

#include "app/config/robot_config.hpp"
#include "app/replay/replay_base_device.hpp"
#include "app/replay/replay_devices.hpp"
#include "app/replay/replay_recording.hpp"
#include "app/robotd/device_set.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

// The recorded channel a pipeline of `cfg` needs and `recording` lacks, or empty: checked before
// the pipelines are built (a pipeline refuses to start without its sensor, less precisely).
std::string replay_missing_channel(const ReplayRecording& recording, const RobotConfig& cfg);

class ReplayProvider {
 public:
  ReplayProvider(const ReplayRecording& recording, const RobotConfig& cfg, const hal::Clock& clock);
  // Puts the recorded devices into their slots (the base; the safety inputs, IMU, ToF, mono, forward and
  // stereo cameras when recorded).
  void fill(DeviceSet& devices);
  // configure + activate; empty string or what failed.
  std::string start();
  bool has_truth() const { return !recording_.log().truth.empty(); }
  hal::Mailbox<sim::GroundTruth>& truth() { return truth_; }
  hal::Mailbox<sim::GroundTruth>& recorder_truth() { return recorder_truth_; }  // a mailbox has one reader
  runtime::LoopBody& truth_loop() { return *truth_loop_; }
  // The recorded channel a pipeline needs and the recording lacks, or empty.
  std::string missing_channel(const RobotConfig& cfg) const { return replay_missing_channel(recording_, cfg); }

 private:
  const ReplayRecording& recording_;
  const RobotConfig& cfg_;
  ReplayBaseDevice base_;
  std::unique_ptr<ReplayImuDevice> imu_;
  std::unique_ptr<ReplayDigitalInputs> inputs_;
  std::unique_ptr<ReplayTofDevice> tof_;
  std::unique_ptr<ReplayCameraDevice> mono_, forward_;
  std::unique_ptr<ReplayStereoDevice> stereo_;
  hal::Mailbox<sim::GroundTruth> truth_, recorder_truth_;
  std::unique_ptr<runtime::LoopBody> truth_loop_;
};

}  // namespace robot::app
