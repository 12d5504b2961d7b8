#pragma once
// Records the run to MCAP: every camera frame, ToF frame, IMU sample and wheel reading, the
// odometry estimate, and ground truth (robot, sensor poses, actors) on /ground_truth/*. Not
// real-time: it runs at its own rate, drains what the devices and loops queued since the last
// cycle, and does the file I/O (as the supervisor side of DESIGN.md section 3 does).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "app/robotd/publication_sink.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"
#include "app/robotd/loop_messages.hpp"
#include "app/robotd/sim_sensor_suite.hpp"
#include "app/robotd/pipelines/pipeline.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/base_command.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::app {

using WheelQueue = hal::SpscQueue<hal::WheelState, 512>;
using SnapshotQueue = hal::SpscQueue<ControlSnapshot, 512>;

class RecorderLoop final : public runtime::LoopBody, public RecordingChannels, public PipelineRecording {
 public:
  RecorderLoop(PublicationSink& writer, SimSensorSuite& sensors, WheelQueue& wheels, SnapshotQueue& snapshots,
               hal::Mailbox<sim::GroundTruth>& truth);
  void step(hal::timestamp_ns now) noexcept override;
  // Drains what is left (after the loops stopped) and finishes the file; empty string or the error.
  std::string finish(hal::timestamp_ns now);
  std::uint64_t messages() const { return writer_.message_count(); }
  std::uint64_t write_errors() const { return write_errors_; }
  // Start-up only. When a loop already reads a device, the recorder takes its copy from that loop:
  // IMU samples from the IMU loop, ToF frames from the pipeline that reads the ToF camera.
  void set_imu_source(ImuQueue* q) { imu_source_ = q; }
  // Start-up only: written once, first, on /robotd/run_info (what a replay rebuilds the robot from).
  void set_run_info(const recording::RunInfo& info);
  void take_tof_frames_from(hal::TofPool& pool) override { tof_source_ = &pool; }
  void take_camera_frames_from(Camera camera, hal::ImagePool& pool) override {
    (camera == Camera::Mono ? mono_source_ : forward_source_) = &pool;
  }
  void take_stereo_frames_from(hal::StereoPool& pool) override { stereo_source_ = &pool; }
  // Start-up only: a pipeline's channels, opened now, drained every cycle.
  void add_source(RecordSource& source) override;

  // RecordingChannels, for the pipelines' sources (recorder thread only).
  std::uint16_t add_channel(const recording::RosSchema& schema, const std::string& topic) override;
  std::vector<std::uint8_t>& buffer() override { return buf_; }
  void write(std::uint16_t ch, std::int64_t stamp_ns) override;

 private:
  std::uint16_t channel(PublicationSink& w, const recording::RosSchema& s, const std::string& topic);
  void record_poses(hal::SpscQueue<sim::SensorTruth, 64>& poses, std::uint16_t ch);
  void record_camera(sim::SimCamera* cam, hal::ImagePool* source, std::uint16_t ch, std::uint16_t pose_ch, const char* frame);
  void record_arms(const sim::SensorTruth& cam_pose);
  void record_stereo();
  void record_tof();
  void record_calibration(hal::timestamp_ns now);
  void record_imu();
  void record_inputs(const ControlSnapshot& snap);

  PublicationSink& writer_;
  SimSensorSuite& sensors_;
  WheelQueue& wheels_;
  SnapshotQueue& snapshots_;
  hal::Mailbox<sim::GroundTruth>& truth_;
  std::map<const recording::RosSchema*, std::uint16_t> schema_ids_;
  std::vector<std::uint8_t> buf_;
  std::vector<std::string> wheel_names_ = {"left_wheel_joint", "right_wheel_joint"};
  std::vector<std::string> arm_joint_names_;
  std::vector<std::uint32_t> seq_;
  std::uint64_t write_errors_ = 0;
  // Channel ids.
  std::uint16_t mono_ = 0, mono_pose_ = 0, fwd_ = 0, fwd_pose_ = 0, left_ = 0, right_ = 0, stereo_pose_ = 0;
  std::uint16_t tof_depth_ = 0, tof_amp_ = 0, tof_pose_ = 0, imu_ = 0, wheels_ch_ = 0, odom_ = 0, gt_odom_ = 0;
  std::uint16_t tof_info_ = 0, tof_mount_ = 0, imu_mount_ = 0;
  std::uint16_t mono_info_ = 0, mono_mount_ = 0;
  std::uint16_t inputs_ch_ = 0;
  bool inputs_written_ = false;
  recording::SafetyInputsReading last_inputs_;  // the last written (a change is recorded)
  bool calibration_written_ = false;
  ImuQueue* imu_source_ = nullptr;
  hal::TofPool* tof_source_ = nullptr;
  hal::ImagePool* mono_source_ = nullptr;
  hal::ImagePool* forward_source_ = nullptr;
  hal::StereoPool* stereo_source_ = nullptr;
  std::vector<RecordSource*> sources_;
  recording::RunInfo run_info_;
  std::uint16_t run_info_ch_ = 0;
  std::vector<std::uint16_t> people_ch_, arm_ch_, arm_model_ch_;
  bool arm_models_written_ = false;
};

// Opens the file of a robotd recording and returns an empty string or the error.
std::string open_recording(recording::McapWriter& writer, const std::string& path);

}  // namespace robot::app
