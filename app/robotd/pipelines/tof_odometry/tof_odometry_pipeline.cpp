#include "app/robotd/pipelines/tof_odometry/tof_odometry_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/imu_loop.hpp"

namespace robot::app {

bool tof_odometry_wanted(const RobotConfig& cfg, const DeviceSet& devices) {
  return cfg.tof_odometry && devices.tof.device && devices.imu.device;
}

std::unique_ptr<Pipeline> make_tof_odometry_pipeline(const PipelineContext& ctx) { return std::make_unique<TofOdometryPipeline>(ctx); }

TofOdometryPipeline::TofOdometryPipeline(const PipelineContext& ctx) : tof_(ctx.devices.tof) {
  claim_reader(ctx, tof_.device, "tof_odometry", "ToF camera");
  const render::CameraIntrinsics& k = tof_.calibration.intrinsics;
  tof::TofOdometryParams p;
  p.intrinsics = {k.width, k.height, k.fx, k.fy, k.cx, k.cy};
  p.base_to_optical = tof_.calibration.base_to_optical;
  p.base_to_imu = ctx.devices.imu.base_to_imu;
  p.wheel_radius_m = ctx.cfg.base.wheel_radius_m;
  p.wheel_separation_m = ctx.cfg.base.wheel_separation_m;
  if (!ctx.imu_loop || !ctx.imu_loop->add_feed(&imu_q_)) throw std::runtime_error("tof_odometry: cannot subscribe to the IMU");
  if (!ctx.base_io.add_wheel_feed(&wheel_q_)) throw std::runtime_error("tof_odometry: cannot subscribe to the wheels");
  tof_loop_ = std::make_unique<TofPipelineLoop>(*tof_.device, p.intrinsics, p.base_to_optical, motion_q_);
  const auto& start = ctx.cfg.sim.base.start;
  // Three frame periods: the transfer, the registration and a frame the pipeline was late for.
  const auto camera_wait = static_cast<hal::timestamp_ns>(3e9 / tof_.rate_hz);
  fusion_loop_ = std::make_unique<OdometryFusionLoop>(p, tof::PlanarPose{start.x_m, start.y_m, start.yaw_rad}, imu_q_, wheel_q_,
                                                      motion_q_, fused_, camera_wait);
  // Frame-driven: polled at twice the frame rate, so that a frame waits at most half a period.
  tof_runner_ = std::make_unique<runtime::LoopRunner>(*tof_loop_, pipeline_loop_config(ctx.cfg, "tof_pipeline", 2.0 * tof_.rate_hz, false));
  fusion_runner_ =
      std::make_unique<runtime::LoopRunner>(*fusion_loop_, pipeline_loop_config(ctx.cfg, "odometry_fusion", ctx.devices.imu.rate_hz, true));
}

std::string TofOdometryPipeline::attach_recording(PipelineRecording& rec) {
  const render::CameraIntrinsics& k = tof_.calibration.intrinsics;
  const std::size_t bytes = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height) * (sizeof(float) + sizeof(std::uint16_t));
  if (tof_record_pool_.configure(8, bytes) != hal::Status::Ok) return "cannot allocate the ToF frame pool";
  tof_loop_->set_recording_pool(&tof_record_pool_);
  rec.take_tof_frames_from(tof_record_pool_);
  fused_record_q_ = std::make_unique<FusedQueue>();
  fusion_loop_->set_recording_feed(fused_record_q_.get());
  rec.add_source(*this);
  return {};
}

void TofOdometryPipeline::open(RecordingChannels& rec) {
  fused_ch_ = rec.add_channel(recording::kOdometrySchema, "/tof_odometry/odom");
}

void TofOdometryPipeline::drain(RecordingChannels& rec) noexcept {
  FusedOdometry f;
  while (fused_record_q_ && fused_record_q_->try_pop(f)) {
    const double lin[3] = {f.vx_mps, f.vy_mps, 0}, ang[3] = {0, 0, f.omega_radps};
    recording::encode_odometry(rec.buffer(), f.timestamp_ns, "odom", "base_link", recording::planar_pose(f.x_m, f.y_m, f.yaw_rad), lin,
                               ang, f.cov_xy_yaw);
    rec.write(fused_ch_, f.timestamp_ns);
  }
}

FusedOdometry TofOdometryPipeline::latest() const {
  FusedOdometry f;
  fused_.read(f);
  return f;
}

// Registrations, and the fused and camera-only estimates' distance from ground truth at the end
// (when the simulator gives one).
void TofOdometryPipeline::report(JsonWriter& j, const ReportView& view) const {
  const FusedOdometry f = latest();
  if (!f.initialised) {
    j.null("tof_odometry");
    return;
  }
  j.begin_object("tof_odometry");
  j.value("frames", f.counters.frames);
  j.value("registrations", f.counters.registrations);
  j.value("invalid_registrations", f.counters.invalid_registrations);
  j.value("frame_gaps", f.counters.gaps);
  j.value("fused_registrations", f.counters.fused);
  j.value("gated_registrations", f.counters.gated);
  j.value("late_registrations", f.counters.late_registrations);
  j.value("fused_position_sigma_m", std::sqrt(std::max(0.0, f.cov_xy_yaw[0] + f.cov_xy_yaw[4])));
  if (view.truth) {
    const sim::GroundTruth& gt = *view.truth;
    j.value("fused_final_error_m", std::hypot(f.x_m - gt.pose.x_m, f.y_m - gt.pose.y_m));
    j.value("fused_yaw_error_deg", std::abs(std::remainder(f.yaw_rad - gt.pose.yaw_rad, 2 * M_PI)) * 180 / M_PI);
    j.value("camera_only_final_error_m", std::hypot(f.camera_x_m - gt.pose.x_m, f.camera_y_m - gt.pose.y_m));
    j.value("camera_only_yaw_error_deg", std::abs(std::remainder(f.camera_yaw_rad - gt.pose.yaw_rad, 2 * M_PI)) * 180 / M_PI);
  } else {
    j.null("fused_final_error_m");
    j.null("fused_yaw_error_deg");
    j.null("camera_only_final_error_m");
    j.null("camera_only_yaw_error_deg");
  }
  j.end_object();
}

}  // namespace robot::app
