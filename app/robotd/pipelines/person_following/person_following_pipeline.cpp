#include "app/robotd/pipelines/person_following/person_following_pipeline.hpp"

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
  if (!runs_on_hardware(ctx.cfg) && !ctx.cfg.world.people.empty()) actors_ = std::make_unique<sim::Actors>(ctx.cfg.world);
  footprint_radius_m_ = 0.5 * ctx.cfg.base.wheel_separation_m + 0.05;
}

std::string PersonFollowingPipeline::attach_recording(PipelineRecording& rec) {
  if (record_pool_.configure(8, pair_bytes_) != hal::Status::Ok) return "cannot allocate the stereo camera's recording pool";
  loop_->set_recording_pool(&record_pool_);
  rec.take_stereo_frames_from(record_pool_);
  loop_->set_output_feed(&out_q_);
  rec.add_source(*this);
  return {};
}

void PersonFollowingPipeline::open(RecordingChannels& rec) {
  target_ch_ = rec.add_channel(recording::kPoseStampedSchema, "/person_following/target");
  cmd_ch_ = rec.add_channel(recording::kTwistStampedSchema, "/person_following/cmd_vel");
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
  }
}

void PersonFollowingPipeline::report(JsonWriter& j, const ReportView& view) const {
  FollowReportInputs in;
  in.log = &loop_->log();
  in.frames = loop_->frames();
  in.params = &params_;
  in.actors = actors_.get();
  in.footprint_radius_m = footprint_radius_m_;
  if (loop_->feeds_obstacle_stop()) in.corridor = &loop_->corridor_stats();
  write_follow_report(j, view, in);
}

}  // namespace robot::app
