#include "app/robotd/pipelines/arm_tracking/arm_tracking_pipeline.hpp"

#include <cmath>
#include <stdexcept>

#include "app/config/arm_model_yaml.hpp"
#include "app/recording/ros_messages.hpp"
#include "hal_sim/sensors/sensor_mount.hpp"
#include "hal_sim/world/arm_models.hpp"

namespace robot::app {

bool arm_tracking_wanted(const RobotConfig& cfg, const DeviceSet& devices) { return cfg.arm_tracking && devices.mono.device; }

std::unique_ptr<Pipeline> make_arm_tracking_pipeline(const PipelineContext& ctx) { return std::make_unique<ArmTrackingPipeline>(ctx); }

ArmTrackingPipeline::ArmTrackingPipeline(const PipelineContext& ctx) {
  const CameraSlot& mono = ctx.devices.mono;
  claim_reader(ctx, mono.device, "arm_tracking", "mono camera");
  frame_bytes_ = static_cast<std::size_t>(mono.calibration.intrinsics.width) * static_cast<std::size_t>(mono.calibration.intrinsics.height);
  articulated::ArmModel model;
  double q0[articulated::kMaxJoints] = {};
  if (!ctx.cfg.arm_tracking_model.empty()) {
    model = load_arm_model(ctx.cfg.arm_tracking_model);  // ConfigError: exit 2 naming the file
    for (int j = 0; j < model.joint_count(); ++j)
      q0[j] = 0.5 * (model.joints[static_cast<std::size_t>(j)].min_rad + model.joints[static_cast<std::size_t>(j)].max_rad);
  } else {
    const auto arm = static_cast<std::size_t>(ctx.cfg.arm_tracking_arm);
    if (runs_on_hardware(ctx.cfg) || arm >= ctx.cfg.world.arms.size())
      throw std::runtime_error("arm_tracking: no arm " + std::to_string(arm) +
                               " in the scenario; give estimators.arm_tracking_model: FILE (robot track-arm's model format)");
    model = sim::arm_model_of(ctx.cfg.world, arm);
    // The robot stands where the scenario starts it; the camera is its mono camera.
    model.camera = mono.calibration.intrinsics;
    model.T_world_cam = sim::world_to_base(ctx.cfg.sim.base.start) * mono.calibration.base_to_optical;
    const sim::ArmSpec& a = ctx.cfg.world.arms[arm];
    for (std::size_t j = 0; j < a.joints.size() && j < articulated::kMaxJoints; ++j)
      q0[j] = a.joints[j].offset_rad + a.joints[j].amplitude_rad * std::sin(a.joints[j].phase_rad);
  }
  loop_ = std::make_unique<ArmTrackingLoop>(*mono.device, model, q0, out_);
  // Frame-driven: polled at twice the frame rate, so that a frame waits at most half a period.
  runner_ = std::make_unique<runtime::LoopRunner>(*loop_, pipeline_loop_config(ctx.cfg, "arm_tracking", 2.0 * mono.rate_hz, false));
}

std::string ArmTrackingPipeline::attach_recording(PipelineRecording& rec) {
  if (record_pool_.configure(8, frame_bytes_) != hal::Status::Ok) return "cannot allocate the mono camera's recording pool";
  loop_->set_recording_pool(&record_pool_);
  rec.take_camera_frames_from(PipelineRecording::Camera::Mono, record_pool_);
  loop_->set_output_feed(&est_q_);
  rec.add_source(*this);
  return {};
}

void ArmTrackingPipeline::open(RecordingChannels& rec) {
  joints_ch_ = rec.add_channel(recording::kJointStateSchema, "/arm_tracking/joints");
}

void ArmTrackingPipeline::drain(RecordingChannels& rec) noexcept {
  ArmTrackingReport r;
  while (est_q_.try_pop(r)) {
    try {
      // Recorder thread (not real time): names built once per joint count.
      if (joint_names_.size() != static_cast<std::size_t>(r.joints)) {
        joint_names_.clear();
        for (int i = 0; i < r.joints; ++i) joint_names_.push_back("joint" + std::to_string(i));
      }
    } catch (const std::exception&) {
      return;
    }
    recording::encode_joint_state(rec.buffer(), r.timestamp_ns, joint_names_, r.q_rad.data(), nullptr, joint_names_.size());
    rec.write(joints_ch_, r.timestamp_ns);
  }
}

void ArmTrackingPipeline::report(JsonWriter& j, const ReportView&) const {
  ArmTrackingReport r;
  if (!out_.read(r) && r.frames == 0) {
    j.null("arm_tracking");
    return;
  }
  j.begin_object("arm_tracking");
  j.value("frames", r.frames);
  j.value("unhealthy_frames", r.unhealthy_frames);
  j.value("skipped_frames", r.skipped_frames);
  j.value("healthy", r.healthy);
  j.value("mean_features_used", r.mean_features_used);
  j.value("occluded_feature_frames", r.occluded_feature_frames);
  j.value("self_occluded_feature_frames", r.self_occluded_feature_frames);
  j.begin_array("joint_deg");
  for (int k = 0; k < r.joints; ++k) j.value(nullptr, r.q_rad[static_cast<std::size_t>(k)] * 180.0 / M_PI);
  j.end_array();
  j.begin_array("joint_sigma_deg");
  for (int k = 0; k < r.joints; ++k) j.value(nullptr, r.q_sigma_rad[static_cast<std::size_t>(k)] * 180.0 / M_PI);
  j.end_array();
  j.end_object();
}

}  // namespace robot::app
