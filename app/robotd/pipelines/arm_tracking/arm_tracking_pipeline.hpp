#pragma once
// The arm tracking pipeline (estimators.arm_tracking, off by default): model-based tracking of an
// arm's joint angles on every mono camera frame (its own loop, frame-driven). The model is
// estimators.arm_tracking_model (a model file, robot track-arm's format) or, in simulation
// without one, arm estimators.arm_tracking_arm of the scenario seen by the mono camera, started at
// the scenario's joint angles at time 0. Reports "arm_tracking". When recording, the recorder
// takes copies of the frames it reads (it is the camera's only reader), and /arm_tracking/joints
// carries each frame's joint estimate (sensor_msgs/JointState, joint<i> positions in rad, named as
// /ground_truth/arms/<i>/joints names them, so a plot shows estimate and truth together).
#include <memory>

#include "app/robotd/pipelines/arm_tracking/arm_tracking_loop.hpp"
#include "app/robotd/pipelines/pipeline.hpp"

namespace robot::app {

bool arm_tracking_wanted(const RobotConfig& cfg, const DeviceSet& devices);
std::unique_ptr<Pipeline> make_arm_tracking_pipeline(const PipelineContext& ctx);

class ArmTrackingPipeline final : public Pipeline, public RecordSource {
 public:
  explicit ArmTrackingPipeline(const PipelineContext& ctx);
  std::vector<runtime::LoopRunner*> runners() override { return {runner_.get()}; }
  std::vector<runtime::LoopRunner*> watched() override { return {runner_.get()}; }
  std::string attach_recording(PipelineRecording& rec) override;
  void report(JsonWriter& j, const ReportView& view) const override;
  void open(RecordingChannels& rec) override;
  void drain(RecordingChannels& rec) noexcept override;

 private:
  ArmEstimateQueue est_q_;
  std::uint16_t joints_ch_ = 0;
  std::vector<std::string> joint_names_;
  mutable hal::Mailbox<ArmTrackingReport> out_;
  hal::ImagePool record_pool_;
  std::size_t frame_bytes_ = 0;
  std::unique_ptr<ArmTrackingLoop> loop_;
  std::unique_ptr<runtime::LoopRunner> runner_;
};

}  // namespace robot::app
