#pragma once
// robotd assembled: devices, loops and their runners, built once from a RobotConfig, then run
// either in lockstep on the simulated clock or on real threads against the monotonic clock.
#include <atomic>
#include <memory>
#include <string>

#include "app/bridge/live_server.hpp"
#include "app/config/robot_config.hpp"
#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/control_loop.hpp"
#include "app/robotd/hil_twin_loop.hpp"
#include "app/robotd/housekeeping_loop.hpp"
#include "app/robotd/imu_loop.hpp"
#include "app/robotd/device_set.hpp"
#include "app/robotd/replay_provider.hpp"
#include "app/robotd/pipelines/registry.hpp"
#include "app/robotd/recorder_loop.hpp"
#include "app/robotd/robot_devices.hpp"
#include "app/robotd/sd_notify.hpp"
#include "app/robotd/status_writer.hpp"
#include "app/robotd/teleop_input.hpp"
#include "app/robotd/sim_physics_loop.hpp"
#include "app/robotd/sim_sensor_suite.hpp"
#include "app/runtime/lockstep_executor.hpp"
#include "app/robotd/trajectory_log.hpp"
#include "app/robotd/truth_driver.hpp"
#include "app/runtime/loop_runner.hpp"
#include "drivers/hal/clock.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

enum class ExecutionMode { Lockstep, Realtime };

struct RunOptions {
  ExecutionMode mode = ExecutionMode::Lockstep;
  double duration_s = 0;        // <= 0: lockstep runs until the mission ends (capped), real time until stopped
  double max_sim_time_s = 600;  // lockstep cap without --duration
  bool print_status = true;
  bool lock_memory = false;     // mlockall before the loops start
  std::string record_path;      // MCAP file to record to (empty: no recording)
  double record_rate_hz = 100;
  // Replay: the recording whose sensors stand in for the simulated ones (lockstep: as fast as the
  // CPU allows; real time: at recorded speed, on the recording's time base); kept alive
  // by the caller for the system's lifetime.
  const ReplayRecording* replay = nullptr;
};

struct RunOutcome {
  double sim_time_s = 0;
  double wall_time_s = 0;
  bool stopped_by_signal = false;
  bool zero_command_sent = false;
  double rss_mb_at_end = -1;
  int realtime_warnings = 0;
  std::string memory_lock_warning;
  std::string recording_error;
  std::string device_fault;  // why a device refused the robot file (the run stopped early), or empty
  std::uint64_t recorded_messages = 0;
};

class RobotSystem {
 public:
  RobotSystem(const RobotConfig& cfg, const RunOptions& opt);
  ~RobotSystem();
  RobotSystem(const RobotSystem&) = delete;
  RobotSystem& operator=(const RobotSystem&) = delete;

  // Brings the devices up (and opens the recording); returns an empty string or what failed.
  std::string start_devices();
  // Serves `robot reset` at path; empty string or why not (the robot runs without it then).
  std::string open_control_socket(const std::string& path);
  const std::string& control_socket() const { return reset_server_.path(); }
  // Runs until the duration ends, the mission ends (lockstep without duration) or `signal_stop`.
  RunOutcome run(const std::atomic<bool>& signal_stop);
  // Real time: the loops' first deadline on the monotonic clock, for a tool that runs a reference
  // loop in phase with them (robot rt-check). Ignored once passed; default 20 ms after run().
  void set_realtime_start(hal::timestamp_ns t) { realtime_start_ns_ = t; }
  // Lockstep only, for tools that look at the robot between steps: advances sim time by `seconds`.
  void advance_lockstep(double seconds, const std::atomic<bool>& stop);
  double sim_time_s() const { return hal::to_seconds(sim_clock_.now()); }
  // After advance_lockstep(): stops the base and finishes the recording, as run() does at its end.
  RunOutcome finish_run();

  const RobotConfig& config() const { return cfg_; }
  const RunOptions& options() const { return opt_; }
  const runtime::LoopRunner& control_runner() const { return *control_runner_; }
  const runtime::LoopRunner& base_io_runner() const { return *base_io_runner_; }
  const runtime::LoopRunner* physics_runner() const { return physics_runner_.get(); }  // null on the robot
  // Every loop that runs, in lockstep order (what report.json lists).
  std::vector<const runtime::LoopRunner*> loops() const;
  const runtime::LoopRunner& housekeeping_runner() const { return *housekeeping_runner_; }
  const HousekeepingLoop& housekeeping() const { return *housekeeping_; }
  const BaseIoLoop& base_io() const { return *base_io_; }
  const RobotDevices& devices() const { return *devices_; }
  RobotDevices& devices() { return *devices_; }
  const runtime::LoopRunner* imu_runner() const { return imu_runner_.get(); }
  const runtime::LoopRunner* hil_runner() const { return hil_runner_.get(); }
  // The loop of that name, or null (a pipeline's loop when the pipeline runs).
  const runtime::LoopRunner* find_loop(const std::string& name) const;
  // One per pipeline_registry() entry, in its order; null where the pipeline does not run.
  const std::vector<std::unique_ptr<Pipeline>>& pipelines() const { return pipelines_; }
  const DeviceSet& device_set() const { return device_set_; }
  const SteeringClaim& steering() const { return steering_; }  // who steers: a pipeline or the waypoints
  const ClaimedMailbox<control::ObstacleAhead>& obstacle_feed() const { return obstacles_; }
  // Replay: the recorded channel a pipeline of this robot needs and the recording lacks, or empty.
  std::string replay_missing_channel() const { return replay_ ? replay_->missing_channel(cfg_) : std::string(); }
  const TrajectoryLog& trajectory() const { return trajectory_; }
  sim::SimWorld& world() { return *world_; }
  SimSensorSuite& sensors() { return *sensors_; }
  const SimSensorSuite& sensors() const { return *sensors_; }
  const SdNotifier& notifier() const { return notifier_; }
  // The live publication layer and its servers (network section), or null / empty.
  const bridge::LiveBus* live_bus() const { return live_bus_.get(); }
  const std::vector<std::unique_ptr<bridge::LiveServer>>& live_servers() const { return live_servers_; }
  const TeleopInput* teleop() const { return teleop_.get(); }

 private:
  void run_lockstep(const std::atomic<bool>& signal_stop, RunOutcome& out);
  void run_realtime(const std::atomic<bool>& signal_stop, RunOutcome& out);
  void stop_base(RunOutcome& out);
  void finish_outputs(RunOutcome& out);
  std::vector<runtime::LoopRunner*> all_runners();

  RobotConfig cfg_;
  RunOptions opt_;
  hal::timestamp_ns realtime_start_ns_ = 0;
  hal::SimClock sim_clock_;
  hal::MonotonicClock mono_clock_;
  hal::OffsetMonotonicClock replay_clock_;  // a replay on the wall clock: the recording's time base
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<RobotDevices> devices_;
  std::unique_ptr<SimSensorSuite> sensors_;
  DeviceSet device_set_;
  SteeringClaim steering_;  // before control_ and the pipelines, which hold on to it
  ClaimedMailbox<control::ObstacleAhead> obstacles_;
  std::unique_ptr<ReplayProvider> replay_;
  std::unique_ptr<runtime::LoopRunner> replay_truth_runner_;
  std::unique_ptr<runtime::LockstepExecutor> lockstep_;
  hal::Mailbox<hal::WheelState> wheels_;
  hal::Mailbox<hal::BaseCommand> commands_;
  hal::Mailbox<ControlSnapshot> snapshots_;
  hal::Mailbox<hal::ImuSample> imu_samples_;
  TrajectoryLog trajectory_;
  SdNotifier notifier_;
  OperatorResetServer reset_server_;
  std::unique_ptr<StatusWriter> status_writer_;  // before the loops that post to it: destroyed after them
  std::unique_ptr<SimPhysicsLoop> physics_;
  std::unique_ptr<BaseIoLoop> base_io_;
  std::unique_ptr<ControlLoop> control_;
  std::unique_ptr<HousekeepingLoop> housekeeping_;
  std::unique_ptr<ImuLoop> imu_loop_;
  std::unique_ptr<HilTwinLoop> hil_loop_;
  std::unique_ptr<runtime::LoopRunner> imu_runner_;
  std::unique_ptr<runtime::LoopRunner> hil_runner_;
  void build_pipelines(bool simulated_truth);
  void build_truth_driver(bool simulated_truth);
  std::unique_ptr<ImuQueue> imu_record_q_;
  std::vector<std::unique_ptr<Pipeline>> pipelines_;
  // mission.driven_on: ground_truth: the simulated operator that steers the waypoints (or null).
  std::unique_ptr<TruthDriver> truth_driver_;
  std::unique_ptr<runtime::LoopRunner> truth_driver_runner_;
  std::unique_ptr<runtime::LoopRunner> physics_runner_;
  std::unique_ptr<runtime::LoopRunner> base_io_runner_;
  std::unique_ptr<runtime::LoopRunner> control_runner_;
  std::unique_ptr<runtime::LoopRunner> housekeeping_runner_;
  // Recording (with a record path) and the live publication layer (with a network server): both
  // are written by the recorder loop.
  std::unique_ptr<recording::McapWriter> writer_;
  std::unique_ptr<bridge::LiveBus> live_bus_;
  std::unique_ptr<TeleopInput> teleop_;
  std::unique_ptr<PublicationSink> sink_;
  std::unique_ptr<WheelQueue> wheel_feed_;
  std::unique_ptr<SnapshotQueue> snapshot_feed_;
  std::unique_ptr<RecorderLoop> recorder_;
  std::unique_ptr<runtime::LoopRunner> recorder_runner_;
  std::vector<std::unique_ptr<bridge::LiveServer>> live_servers_;  // last: stopped and destroyed first
  std::string start_recorder();
  void stop_live_servers();
};

}  // namespace robot::app
