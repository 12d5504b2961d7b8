#include "app/robotd/pipelines/person_following/person_following_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "app/config/config_error.hpp"
#include "app/recording/ros_messages.hpp"

#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/pipelines/person_following/follow_report.hpp"

namespace robot::app {

bool person_following_wanted(const RobotConfig& cfg, const DeviceSet& devices) { return cfg.person_following && devices.stereo.device; }

std::unique_ptr<Pipeline> make_person_following_pipeline(const PipelineContext& ctx) {
  return std::make_unique<PersonFollowingPipeline>(ctx);
}

PersonFollowingPipeline::PersonFollowingPipeline(const PipelineContext& ctx) {
  const StereoSlot& st = ctx.devices.stereo;
  claim_reader(ctx, st.device, "person_following", "stereo camera");
  pair_bytes_ = 2 * static_cast<std::size_t>(st.left.intrinsics.width) * static_cast<std::size_t>(st.left.intrinsics.height);
  hal::Mailbox<SteeringCommand>* steering = ctx.steering.claim("person_following");
  if (!steering)
    throw ConfigError(ctx.cfg.scenario, 0, 0, "estimators.person_following",
                      "the steering is already claimed by " + ctx.steering.owner() + " (one pipeline drives the robot at a time)");
  params_.follower.k_distance_per_s = ctx.cfg.gains.k_distance_per_s;
  params_.follower.k_bearing_per_s = ctx.cfg.gains.k_heading_per_s;
  params_.log_capacity = static_cast<std::size_t>(st.rate_hz * 3600.0) + 16;  // an hour of frames
  if (!ctx.base_io.add_wheel_feed(&wheel_q_)) throw std::runtime_error("person_following: cannot subscribe to the wheels");
  loop_ = std::make_unique<PersonFollowingLoop>(*st.device, st.left.intrinsics, st.baseline_m, st.left.base_to_optical, params_, wheel_q_,
                                                *steering, ctx.cfg.base.wheel_radius_m);
  // The stop for what is ahead, unless another pipeline already feeds it (scene reconstruction,
  // registered first, sees the floor-level obstacles the corridor band leaves out).
  if (ctx.cfg.obstacle_stop)
    if (hal::Mailbox<control::ObstacleAhead>* feed = ctx.obstacles.claim("person_following")) loop_->set_obstacle_feed(feed, ctx.cfg.base.footprint_radius_m);
  runner_ = std::make_unique<runtime::LoopRunner>(*loop_, pipeline_loop_config(ctx.cfg, "person_following", 2.0 * st.rate_hz, false));
  if (!runs_on_hardware(ctx.cfg) && !ctx.cfg.world.people.empty()) actors_ = ctx.sim_actors;
  footprint_radius_m_ = 0.5 * ctx.cfg.base.wheel_separation_m + 0.05;
  const render::CameraIntrinsics& k = st.left.intrinsics;
  camera_half_fov_rad_ = std::atan2(0.5 * k.width, k.fx);
  const Eigen::Vector3d axis = st.left.base_to_optical.linear() * Eigen::Vector3d::UnitZ();
  camera_x_m_ = st.left.base_to_optical.translation().x();
  camera_y_m_ = st.left.base_to_optical.translation().y();
  camera_yaw_rad_ = std::atan2(axis.y(), axis.x());
}

std::string PersonFollowingPipeline::attach_recording(PipelineRecording& rec) {
  if (record_pool_.configure(8, pair_bytes_) != hal::Status::Ok) return "cannot allocate the stereo camera's recording pool";
  loop_->set_recording_pool(&record_pool_);
  rec.take_stereo_frames_from(record_pool_);
  loop_->set_output_feed(&out_q_);
  if (mask_pool_.configure(4, pair_bytes_ / 2) != hal::Status::Ok) return "cannot allocate the motion mask's recording pool";
  loop_->set_mask_feed(&mask_pool_);
  record_mask_ = true;
  rec.add_source(*this);
  return {};
}

void PersonFollowingPipeline::open(RecordingChannels& rec) {
  target_ch_ = rec.add_channel(recording::kPoseStampedSchema, "/person_following/target");
  cmd_ch_ = rec.add_channel(recording::kTwistStampedSchema, "/person_following/cmd_vel");
  state_ch_ = rec.add_channel(recording::kStringSchema, "/person_following/state");
  if (record_mask_) mask_ch_ = rec.add_channel(recording::kImageSchema, "/person_following/motion_mask");
  state_text_.reserve(512);
}

void PersonFollowingPipeline::drain(RecordingChannels& rec) noexcept {
  FollowFrame f;
  while (out_q_.try_pop(f)) {
    if (f.fix) {
      recording::Pose3 p;
      p.position[0] = f.x_base_m;
      p.position[1] = f.y_base_m;
      recording::encode_pose_stamped(rec.buffer(), f.timestamp_ns, "base_link", p);
      rec.write(target_ch_, f.timestamp_ns);
    }
    recording::encode_twist_stamped(rec.buffer(), f.timestamp_ns, "base_link", f.linear_mps, f.angular_radps);
    rec.write(cmd_ch_, f.timestamp_ns);
    char text[400];
    char obstacle[32] = "null";
    if (f.obstacle) std::snprintf(obstacle, sizeof obstacle, "%.3f", f.obstacle_m);
    const int n = std::snprintf(text, sizeof text,
                                "{\"stamp_ns\":%lld,\"track\":\"%s\",\"mode\":\"%s\",\"healthy\":%s,\"fix\":%s,\"confidence\":%.3f,"
                                "\"x_m\":%.3f,\"y_m\":%.3f,\"linear_mps\":%.3f,\"angular_radps\":%.3f,\"obstacle_ahead_m\":%s}",
                                static_cast<long long>(f.timestamp_ns), moving_objects::to_string(f.state), control::to_string(f.mode),
                                f.healthy ? "true" : "false", f.fix ? "true" : "false", f.confidence, f.x_base_m, f.y_base_m, f.linear_mps,
                                f.angular_radps, obstacle);
    state_text_.assign(text, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof text) - 1)));
    recording::encode_string(rec.buffer(), state_text_);
    rec.write(state_ch_, f.timestamp_ns);
  }
  if (!record_mask_) return;
  for (hal::ImagePool::Lease m = mask_pool_.acquire_oldest(); m.valid(); m = mask_pool_.acquire_oldest()) {
    const hal::ImageFrame& im = m.meta();
    recording::encode_image(rec.buffer(), im.timestamp_ns, "stereo_left_optical", im.image.width, im.image.height, "mono8", im.image.stride_bytes,
                            m.bytes());
    rec.write(mask_ch_, im.timestamp_ns);
  }
}

void PersonFollowingPipeline::report(JsonWriter& j, const ReportView& view) const {
  FollowReportInputs in;
  in.log = &loop_->log();
  in.frames = loop_->frames();
  in.params = &params_;
  in.actors = actors_;
  in.footprint_radius_m = footprint_radius_m_;
  in.camera_half_fov_rad = camera_half_fov_rad_;
  in.camera_x_m = camera_x_m_;
  in.camera_y_m = camera_y_m_;
  in.camera_yaw_rad = camera_yaw_rad_;
  if (loop_->feeds_obstacle_stop()) in.corridor = &loop_->corridor_stats();
  write_follow_report(j, view, in);
}

}  // namespace robot::app
