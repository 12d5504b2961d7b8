#pragma once
// The ToF odometry pipeline (estimators.tof_odometry): ego-motion on every ToF frame (its own
// loop, frame-driven) fused with the IMU and the wheels in a Kalman filter (a loop at the IMU
// rate). Runs when the robot has a ToF camera and an IMU. Records /tof_odometry/odom; reports
// "tof_odometry" with the truth-based errors when the simulator gives a truth.
#include <memory>

#include "app/robotd/pipelines/pipeline.hpp"
#include "app/robotd/pipelines/tof_odometry/odometry_fusion_loop.hpp"
#include "app/robotd/pipelines/tof_odometry/tof_pipeline_loop.hpp"

namespace robot::app {

bool tof_odometry_wanted(const RobotConfig& cfg, const DeviceSet& devices);
std::unique_ptr<Pipeline> make_tof_odometry_pipeline(const PipelineContext& ctx);

class TofOdometryPipeline final : public Pipeline, private RecordSource {
 public:
  explicit TofOdometryPipeline(const PipelineContext& ctx);
  std::vector<runtime::LoopRunner*> runners() override { return {tof_runner_.get(), fusion_runner_.get()}; }
  std::vector<runtime::LoopRunner*> watched() override { return {fusion_runner_.get()}; }
  std::string attach_recording(PipelineRecording& rec) override;
  void report(JsonWriter& j, const ReportView& view) const override;
  // The latest fused estimate (initialised == false before the first).
  FusedOdometry latest() const;

 private:
  void open(RecordingChannels& rec) override;
  void drain(RecordingChannels& rec) noexcept override;

  ImuQueue imu_q_;
  WheelFeedQueue wheel_q_;
  MotionQueue motion_q_;
  mutable hal::Mailbox<FusedOdometry> fused_;
  hal::TofPool tof_record_pool_;
  std::unique_ptr<FusedQueue> fused_record_q_;
  std::uint16_t fused_ch_ = 0;
  std::unique_ptr<TofPipelineLoop> tof_loop_;
  std::unique_ptr<OdometryFusionLoop> fusion_loop_;
  std::unique_ptr<runtime::LoopRunner> tof_runner_, fusion_runner_;
  const TofSlot& tof_;
};

}  // namespace robot::app
