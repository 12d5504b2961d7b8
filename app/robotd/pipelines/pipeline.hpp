#pragma once
// What an estimator pipeline is to robotd's core (DESIGN.md section 3): its loops, what the
// watchdog waits on, what it records and its part of report.json. A pipeline lives in its own
// folder under app/robotd/pipelines/, is registered once (registry.cpp) and switched on by the
// robot file; the core knows pipelines only through this interface.
#include <cstdint>
#include <string>
#include <vector>

#include "app/config/robot_config.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/report/json_writer.hpp"
#include "app/config/config_error.hpp"
#include "app/robotd/device_set.hpp"
#include "app/robotd/pipelines/device_readers.hpp"
#include "app/robotd/steering.hpp"
#include "app/robotd/trajectory_log.hpp"
#include "control/obstacle_guard.hpp"
#include "app/runtime/loop_runner.hpp"
#include "hal_sim/sim_world.hpp"
#include "hal_sim/world/actors.hpp"

namespace robot::app {

class BaseIoLoop;
class ImuLoop;

// What the core offers a pipeline at start-up.
struct PipelineContext {
  const RobotConfig& cfg;
  const DeviceSet& devices;
  ImuLoop* imu_loop;    // subscribe to IMU samples (null when the robot has no IMU)
  BaseIoLoop& base_io;  // subscribe to wheel readings
  SteeringClaim& steering;  // a pipeline that drives the robot claims it (steering.hpp)
  // A pipeline that sees obstacles ahead feeds the safety supervisor's obstacle stop through it.
  ClaimedMailbox<control::ObstacleAhead>& obstacles;
  DeviceReaders& readers;  // claim each camera the pipeline reads
  // The simulator when it moves the robot (null on a robot, in a replay, with drives in another
  // process): a simulated stand-in for a person (the teacher of a teach run) may subscribe to its
  // ground truth at start-up.
  sim::SimWorld* sim_world = nullptr;
  // The simulated people as the world moves them (waits for the robot included): ground truth for
  // a report. Null on a robot; in a replay they walk their scripts.
  const sim::Actors* sim_actors = nullptr;
  // The run's trajectory with the simulator's truth (null without one): what a pipeline writes when
  // the run ends (a teach map's true path) must not depend on whether a report was asked for.
  const TrajectoryLog* truth_trajectory = nullptr;
};

// Claims `device` for `pipeline`; throws the configuration error naming both pipelines if taken.
inline void claim_reader(const PipelineContext& ctx, const void* device, const char* pipeline, const char* what) {
  const std::string owner = ctx.readers.claim(device, pipeline);
  if (!owner.empty())
    throw ConfigError(ctx.cfg.source_file, 0, 0, "estimators",
                      std::string(pipeline) + " and " + owner + " would both read the " + what +
                          " (each frame goes to one reader); switch one of them off");
}

// The recorder's side of a pipeline's recorded channels (it owns the MCAP file and its buffer).
class RecordingChannels {
 public:
  virtual std::uint16_t add_channel(const recording::RosSchema& schema, const std::string& topic) = 0;
  virtual std::vector<std::uint8_t>& buffer() = 0;  // encode a message here, then write() it
  virtual void write(std::uint16_t channel, std::int64_t stamp_ns) = 0;

 protected:
  ~RecordingChannels() = default;
};

// A pipeline's recorded output: channels opened once, drained on the recorder's thread.
class RecordSource {
 public:
  virtual ~RecordSource() = default;
  virtual void open(RecordingChannels& rec) = 0;
  virtual void drain(RecordingChannels& rec) noexcept = 0;
};

// When recording, what a pipeline may hand the recorder (start-up only).
class PipelineRecording {
 public:
  virtual void add_source(RecordSource& source) = 0;
  // A pipeline that is a sensor's only reader passes the recorder copies of its frames
  // (frame_copy.hpp), into a pool the pipeline owns.
  virtual void take_tof_frames_from(hal::TofPool& pool) = 0;
  enum class Camera { Mono, Forward };
  virtual void take_camera_frames_from(Camera camera, hal::ImagePool& pool) = 0;
  virtual void take_stereo_frames_from(hal::StereoPool& pool) = 0;

 protected:
  ~PipelineRecording() = default;
};

// What report.json knows of the run when a pipeline writes its section.
struct ReportView {
  const sim::GroundTruth* truth = nullptr;  // the simulator's, at the end (null on the robot)
  const TrajectoryLog* trajectory = nullptr;  // the run's true path (null without a ground truth)
  std::string report_dir;  // where report.json goes: a pipeline may put its plots beside it (empty: none)
  std::int64_t scenario_start_ns = 0;  // the simulated scenario's time 0 on the robot clock (actors, lighting)
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  // Its loops, in the order they step at equal timestamps in lockstep.
  virtual std::vector<runtime::LoopRunner*> runners() = 0;
  // The loops the watchdog waits on (a pipeline that stalls stops the watchdog being fed).
  virtual std::vector<runtime::LoopRunner*> watched() = 0;
  // Start-up, with a recording only; empty string or what failed.
  virtual std::string attach_recording(PipelineRecording& rec) = 0;
  // Its own section(s) of report.json (the core writes each loop's section).
  virtual void report(JsonWriter& j, const ReportView& view) const = 0;
};

// A pipeline loop's configuration: at loops.pipelines' priority and CPU.
runtime::LoopConfig pipeline_loop_config(const RobotConfig& cfg, const char* name, double rate_hz, bool realtime_critical);

}  // namespace robot::app
