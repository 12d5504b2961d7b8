#include "app/robotd/robot_system.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "app/report/process_memory.hpp"
#include "app/runtime/lockstep_executor.hpp"
#include "app/runtime/realtime_executor.hpp"
#include "app/robotd/stop_signals.hpp"
#include "app/runtime/thread_setup.hpp"

namespace robot::app {

namespace {
std::size_t trajectory_capacity(const RobotConfig& cfg, const RunOptions& opt) {
  // At most an hour of samples: a longer run keeps its newest hour (a ring), so memory stays bounded.
  const double wanted = opt.duration_s > 0 ? opt.duration_s : (opt.mode == ExecutionMode::Lockstep ? opt.max_sim_time_s : 3600.0);
  const double seconds = std::min(wanted, 3600.0);
  return static_cast<std::size_t>(std::ceil(seconds * cfg.housekeeping_loop.rate_hz)) + 16;
}

runtime::LoopConfig loop_config(const char* name, const LoopSettings& s, bool critical) {
  runtime::LoopConfig c;
  c.name = name;
  c.rate_hz = s.rate_hz;
  c.priority = s.priority;
  c.cpu = s.cpu;
  c.realtime_critical = critical;
  c.warmup_cycles = static_cast<std::uint64_t>(std::ceil(s.rate_hz));  // the first second
  return c;
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

RobotSystem::RobotSystem(const RobotConfig& cfg, const RunOptions& opt)
    : cfg_(cfg), opt_(opt), trajectory_(trajectory_capacity(cfg, opt)) {
  world_ = std::make_unique<sim::SimWorld>(cfg_.sim.base);
  world_->set_estop_events(cfg_.sim.estop_events);
  world_->set_reset_events(cfg_.sim.reset_events);
  // A replay's sensors are the recording's: the simulator renders nothing.
  RobotConfig rendered = cfg_;
  if (opt_.replay) {
    rendered.sensors.mono.enabled = rendered.sensors.forward.enabled = rendered.sensors.stereo.enabled = false;
    rendered.sensors.tof.enabled = rendered.sensors.imu.enabled = false;
  }
  sensors_ = std::make_unique<SimSensorSuite>(rendered, *world_);

  // Drivers read time through a Clock: the simulated one in lockstep, the monotonic one otherwise.
  const hal::Clock& driver_clock = opt_.mode == ExecutionMode::Lockstep ? static_cast<const hal::Clock&>(sim_clock_) : mono_clock_;
  devices_ = std::make_unique<RobotDevices>(cfg_, *world_, driver_clock);
  device_set_ = assemble_devices(cfg_, *devices_, *sensors_);
  if (opt_.replay) {
    const hal::Clock& replay_clock = opt_.mode == ExecutionMode::Lockstep ? static_cast<const hal::Clock&>(sim_clock_) : replay_clock_;
    replay_ = std::make_unique<ReplayProvider>(*opt_.replay, cfg_, replay_clock);
    replay_->fill(device_set_);
    if (opt_.mode == ExecutionMode::Lockstep) sim_clock_.advance_to(opt_.replay->time_origin_ns());
  }

  physics_ = std::make_unique<SimPhysicsLoop>(*world_);
  base_io_ = std::make_unique<BaseIoLoop>(*device_set_.base, wheels_, commands_, cfg_.safety.command_timeout_s);
  control_ = std::make_unique<ControlLoop>(cfg_, wheels_, commands_, snapshots_, device_set_.inputs, &operator_reset_requests(), &steering_, &obstacles_);
  HousekeepingOptions hk;
  hk.print_status = opt_.print_status;
  hk.status_is_tty = isatty(STDOUT_FILENO) != 0;
  hk.watchdog_check_s = cfg_.watchdog_check_s;
  if (opt_.mode == ExecutionMode::Realtime && opt_.print_status) {
    status_writer_ = std::make_unique<StatusWriter>(STDOUT_FILENO);
    hk.writer = status_writer_.get();
  }
  // On the real robot the simulator does not run: no physics loop, no ground truth. Nor is there
  // a truth when the drives run in another process (they move a base of their own).
  // A replay has the recording's truth, if it has one, and moves no simulated base.
  const bool simulated = !runs_on_hardware(cfg_) && !opt_.replay;
  const bool has_truth = opt_.replay ? replay_->has_truth()
                                     : simulated && !(cfg_.drivers.hil && cfg_.base.driver == "cia402" && bus_is_unix_socket(cfg_.drivers.can_interface));
  hal::Mailbox<sim::GroundTruth>* truth = opt_.replay ? &replay_->truth() : &world_->ground_truth();
  housekeeping_ = std::make_unique<HousekeepingLoop>(hk, snapshots_, has_truth ? truth : nullptr, trajectory_, notifier_);
  if (opt_.replay)
    replay_truth_runner_ = std::make_unique<runtime::LoopRunner>(replay_->truth_loop(), loop_config("replay_truth", cfg_.control_loop, false));

  LoopSettings physics_settings{cfg_.sim.physics_rate_hz, cfg_.base_io_loop.priority, -1};
  if (simulated) physics_runner_ = std::make_unique<runtime::LoopRunner>(*physics_, loop_config("sim_physics", physics_settings, false));
  base_io_runner_ = std::make_unique<runtime::LoopRunner>(*base_io_, loop_config("base_io", cfg_.base_io_loop, true));
  runtime::LoopConfig control_cfg = loop_config("control", cfg_.control_loop, true);
  // A quarter period after base I/O: the command is computed from the wheel state base I/O has just
  // read (never a race between the two), the two do not wake in the same instant, and the
  // simulator's physics ticks (whole milliseconds at 1 kHz) fall between control's deadlines.
  control_cfg.phase_ns = static_cast<hal::duration_ns>(0.25e9 / cfg_.control_loop.rate_hz);
  control_runner_ = std::make_unique<runtime::LoopRunner>(*control_, control_cfg);
  housekeeping_runner_ =
      std::make_unique<runtime::LoopRunner>(*housekeeping_, loop_config("housekeeping", cfg_.housekeeping_loop, false));
  housekeeping_->watch(*base_io_runner_);
  housekeeping_->watch(*control_runner_);
  // The IMU loop: the MTi driver (HIL, robot) or the simulated IMU, read in one place.
  if (device_set_.imu.device) {
    imu_loop_ = std::make_unique<ImuLoop>(*device_set_.imu.device, opt_.replay ? nullptr : devices_->imu(), imu_samples_);
    LoopSettings imu{2.0 * device_set_.imu.rate_hz, imu_loop_priority(cfg_.base_io_loop), cfg_.base_io_loop.cpu};
    imu_runner_ = std::make_unique<runtime::LoopRunner>(*imu_loop_, loop_config("imu", imu, true));
    housekeeping_->watch(*imu_runner_);
  }
  build_pipelines(has_truth && simulated);
  // After the pipelines: one that steers (teach, repeat, following) must not lose the steering
  // to the mission without a word.
  if (cfg_.mission_driven_on == MissionDrive::GroundTruth) build_truth_driver(has_truth && simulated);
  if (cfg_.network.teleop()) {
    teleop_ = std::make_unique<TeleopInput>();
    const std::string owner = teleop_->claim(steering_, driver_clock, hal::from_seconds(cfg_.steering_timeout_s));
    if (!owner.empty())
      throw ConfigError(cfg_.source_file, 0, 0, "network", "teleoperation (network.foxglove.teleop / network.ros2.cmd_vel) and the " +
                                                               owner + " pipeline both want to steer the robot: switch one off");
  }
  // The network servers exist from here (a server this build lacks is a configuration error);
  // they start serving once the recorder has declared the channels (start_devices).
  if (cfg_.network.any()) {
    live_bus_ = std::make_unique<bridge::LiveBus>();
    live_servers_ = bridge::make_live_servers({cfg_.network, *live_bus_, teleop_.get()});
  }
  if (devices_->hil()) {
    hil_loop_ = std::make_unique<HilTwinLoop>(*devices_->hil());
    hil_runner_ = std::make_unique<runtime::LoopRunner>(*hil_loop_, loop_config("hil_twins", physics_settings, false));
  }
}

RobotSystem::~RobotSystem() { stop_live_servers(); }

void RobotSystem::stop_live_servers() {
  for (auto& s : live_servers_) s->stop();
}

void RobotSystem::build_pipelines(bool simulated_truth) {
  DeviceReaders readers;
  const PipelineContext ctx{cfg_, device_set_, imu_loop_.get(), *base_io_, steering_, obstacles_, readers,
                            simulated_truth ? world_.get() : nullptr, runs_on_hardware(cfg_) ? nullptr : &sensors_->actors(),
                            simulated_truth ? &trajectory_ : nullptr};
  for (const PipelineEntry& e : pipeline_registry()) {
    if (!e.wanted(cfg_, device_set_)) {
      pipelines_.push_back(nullptr);
      continue;
    }
    pipelines_.push_back(e.make(ctx));
    for (runtime::LoopRunner* r : pipelines_.back()->watched()) housekeeping_->watch(*r);
  }
  if (obstacles_.claimed() && cfg_.obstacle_stop) control_->enable_obstacle_stop();
}

void RobotSystem::build_truth_driver(bool simulated_truth) {
  const std::string& file = cfg_.mission_driven_on_file.empty() ? cfg_.source_file : cfg_.mission_driven_on_file;
  const char* key = "mission.driven_on";
  if (!simulated_truth)
    throw ConfigError(file, 0, 0, key,
                      "ground_truth steers the mission on the simulator's true pose, and this run has none (a robot, a replay or "
                      "drives in another process): only a simulated run may use it; use odometry");
  hal::Mailbox<SteeringCommand>* steering = steering_.claim("mission_on_ground_truth");
  if (!steering)
    throw ConfigError(file, 0, 0, key,
                      "ground_truth drives the waypoint mission, but the " + steering_.owner() +
                          " pipeline already steers the robot: switch one of them off");
  const double rate_hz = cfg_.control_loop.rate_hz;
  truth_driver_ = std::make_unique<TruthDriver>(world_->add_truth_subscriber(), *steering, cfg_.waypoints, cfg_.mission, cfg_.gains,
                                                cfg_.limits, rate_hz);
  truth_driver_runner_ = std::make_unique<runtime::LoopRunner>(*truth_driver_, pipeline_loop_config(cfg_, "truth_driver", rate_hz, false));
  housekeeping_->watch(*truth_driver_runner_);
}

std::string RobotSystem::start_devices() {
  const std::string dev_err = devices_->start();
  if (!dev_err.empty()) return dev_err;
  if (replay_) {
    const std::string err = replay_->start();
    if (!err.empty()) return err;
  }
  const std::string sensors = sensors_->start();
  if (!sensors.empty()) return sensors;
  if (opt_.record_path.empty() && !cfg_.network.any()) return {};
  const std::string err = start_recorder();
  if (!err.empty()) return err;
  // The servers start once the recorder has declared its channels (they advertise them).
  for (auto& srv : live_servers_) {
    const std::string serr = srv->start();
    if (!serr.empty()) return std::string(srv->name()) + ": " + serr;
  }
  return {};
}

std::string RobotSystem::start_recorder() {
  if (!opt_.record_path.empty()) {
    writer_ = std::make_unique<recording::McapWriter>();
    const std::string err = open_recording(*writer_, opt_.record_path);
    if (!err.empty()) return "recording: " + err;
  }
  sink_ = std::make_unique<PublicationSink>(writer_.get(), live_bus_.get());
  wheel_feed_ = std::make_unique<WheelQueue>();
  snapshot_feed_ = std::make_unique<SnapshotQueue>();
  base_io_->set_recording_feed(wheel_feed_.get());
  control_->set_recording_feed(snapshot_feed_.get());
  recorder_ = std::make_unique<RecorderLoop>(*sink_, *sensors_, *wheel_feed_, *snapshot_feed_,
                                             replay_ ? replay_->recorder_truth() : world_->add_truth_subscriber());
  recorder_->set_run_info({cfg_.robot_name, cfg_.scenario, cfg_.sim.seed, !runs_on_hardware(cfg_)});
  if (imu_loop_ && sensors_->imu()) {
    imu_record_q_ = std::make_unique<ImuQueue>();
    imu_loop_->set_recording_feed(imu_record_q_.get());
    recorder_->set_imu_source(imu_record_q_.get());
  }
  const auto& registry = pipeline_registry();
  for (std::size_t i = 0; i < pipelines_.size(); ++i) {
    if (!pipelines_[i]) continue;
    const std::string perr = pipelines_[i]->attach_recording(*recorder_);
    if (!perr.empty()) return std::string("recording: ") + registry[i].name + ": " + perr;
  }
  runtime::LoopConfig rc;
  rc.name = "recorder";
  rc.rate_hz = opt_.record_rate_hz;
  rc.realtime_critical = false;
  // The recorder writes files and feeds the network: it runs with housekeeping, under every pipeline.
  rc.priority = cfg_.housekeeping_loop.priority;
  rc.cpu = cfg_.housekeeping_loop.cpu;
  recorder_runner_ = std::make_unique<runtime::LoopRunner>(*recorder_, rc);
  return {};
}

const runtime::LoopRunner* RobotSystem::find_loop(const std::string& name) const {
  for (const runtime::LoopRunner* l : loops())
    if (name == l->config().name) return l;
  return nullptr;
}

std::vector<const runtime::LoopRunner*> RobotSystem::loops() const {
  std::vector<const runtime::LoopRunner*> r;
  for (runtime::LoopRunner* l : const_cast<RobotSystem*>(this)->all_runners()) r.push_back(l);
  return r;
}

std::string RobotSystem::open_control_socket(const std::string& path) {
  const std::string err = reset_server_.open(path);
  if (err.empty()) housekeeping_->serve_resets(&reset_server_, &operator_reset_requests());
  return err;
}

std::vector<runtime::LoopRunner*> RobotSystem::all_runners() {
  // Order = order at equal timestamps in lockstep: the world moves, sensors see it, the robot reacts.
  std::vector<runtime::LoopRunner*> r;
  if (physics_runner_) r.push_back(physics_runner_.get());
  if (replay_truth_runner_) r.push_back(replay_truth_runner_.get());
  if (hil_runner_) r.push_back(hil_runner_.get());
  for (runtime::LoopRunner* s : sensors_->runners()) r.push_back(s);
  if (imu_runner_) r.push_back(imu_runner_.get());
  r.push_back(base_io_runner_.get());
  // The pipelines read what the device loops have just produced (at equal timestamps).
  for (const auto& p : pipelines_)
    if (p)
      for (runtime::LoopRunner* l : p->runners()) r.push_back(l);
  if (truth_driver_runner_) r.push_back(truth_driver_runner_.get());
  r.push_back(control_runner_.get());
  if (recorder_runner_) r.push_back(recorder_runner_.get());
  r.push_back(housekeeping_runner_.get());
  return r;
}

void RobotSystem::advance_lockstep(double seconds, const std::atomic<bool>& stop) {
  if (!lockstep_) {
    lockstep_ = std::make_unique<runtime::LockstepExecutor>(sim_clock_);
    for (runtime::LoopRunner* r : all_runners()) lockstep_->add(*r);
  }
  lockstep_->run_until(sim_clock_.now() + hal::from_seconds(seconds), stop);
}

RunOutcome RobotSystem::run(const std::atomic<bool>& signal_stop) {
  RunOutcome out;
  if (opt_.lock_memory) {
    const runtime::SetupResult r = runtime::lock_process_memory();
    if (!r.ok) out.memory_lock_warning = r.message;
  }
  notifier_.notify("READY=1");
  const double w0 = wall_seconds();
  if (opt_.mode == ExecutionMode::Lockstep) {
    run_lockstep(signal_stop, out);
  } else {
    run_realtime(signal_stop, out);
  }
  out.wall_time_s = wall_seconds() - w0;
  out.stopped_by_signal = signal_stop.load();
  if (const char* why = devices_->fatal_error()) out.device_fault = why;
  notifier_.notify("STOPPING=1");
  housekeeping_->finish_status();
  // The last sample taken inside the running loops: memory in use while the robot runs, not
  // what tear-down code touches afterwards.
  out.rss_mb_at_end = housekeeping_->rss_mb_latest() >= 0 ? housekeeping_->rss_mb_latest() : resident_set_mb();
  finish_outputs(out);
  return out;
}

void RobotSystem::run_lockstep(const std::atomic<bool>& signal_stop, RunOutcome& out) {
  if (!lockstep_) {
    lockstep_ = std::make_unique<runtime::LockstepExecutor>(sim_clock_);
    for (runtime::LoopRunner* r : all_runners()) lockstep_->add(*r);
  }
  runtime::LockstepExecutor& exec = *lockstep_;
  const hal::timestamp_ns start = sim_clock_.now();
  if (opt_.duration_s > 0) {
    exec.run_until(start + hal::from_seconds(opt_.duration_s), signal_stop);
  } else {
    // No duration: run until the mission is over and the robot has settled for a second.
    const hal::timestamp_ns cap = start + hal::from_seconds(opt_.max_sim_time_s);
    hal::timestamp_ns t = start;
    while (!signal_stop.load() && t < cap) {
      t = exec.run_until(std::min(cap, t + hal::kNsPerS), signal_stop);
      const ControlSnapshot& s = housekeeping_->snapshot();
      if (s.mission_done && s.mission_done_ns > 0 && t - s.mission_done_ns >= hal::kNsPerS) break;
      if (devices_->fatal_error()) break;
    }
  }
  out.sim_time_s = hal::to_seconds(sim_clock_.now() - start);
}

void RobotSystem::run_realtime(const std::atomic<bool>& signal_stop, RunOutcome& out) {
  std::atomic<bool> stop{false};
  runtime::RealtimeExecutor exec;
  for (runtime::LoopRunner* r : all_runners()) exec.add(*r);
  hal::MonotonicClock clock;
  const hal::timestamp_ns now = clock.now();
  const hal::timestamp_ns start = realtime_start_ns_ > now ? realtime_start_ns_ : now + 20 * hal::kNsPerMs;  // let every thread get ready
  if (replay_) {
    // At recorded speed on the recording's own time base (from its time origin, as the lockstep
    // clock): the devices hand out what was recorded up to now, and every loop sees that time.
    const hal::timestamp_ns shift = start - opt_.replay->time_origin_ns();
    replay_clock_.set_origin(shift);
    exec.set_time_origin(shift);
  } else {
    sensors_->set_scenario_start(start);
  }
  exec.start(start, stop);
  const hal::timestamp_ns end = opt_.duration_s > 0 ? start + hal::from_seconds(opt_.duration_s) : INT64_MAX;
  while (!signal_stop.load() && clock.now() < end && !devices_->fatal_error())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stop.store(true);
  exec.join();
  out.realtime_warnings = exec.warnings();
  out.sim_time_s = hal::to_seconds(clock.now() - start);
}

RunOutcome RobotSystem::finish_run() {
  RunOutcome out;
  out.sim_time_s = sim_time_s();
  out.rss_mb_at_end = resident_set_mb();
  finish_outputs(out);
  return out;
}

void RobotSystem::finish_outputs(RunOutcome& out) {
  stop_base(out);
  if (recorder_) {
    out.recording_error = recorder_->finish(opt_.mode == ExecutionMode::Lockstep ? sim_clock_.now() : hal::MonotonicClock().now());
    out.recorded_messages = sink_->records() ? recorder_->messages() : 0;
  }
  stop_live_servers();
}

void RobotSystem::stop_base(RunOutcome& out) {
  // The loops are stopped: this thread is now the only writer to the base.
  out.zero_command_sent = devices_->stop();
  sensors_->stop();
}

}  // namespace robot::app
