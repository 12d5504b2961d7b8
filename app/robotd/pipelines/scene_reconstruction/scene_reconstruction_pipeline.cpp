#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_pipeline.hpp"

#include <cmath>

#include "app/config/config_error.hpp"
#include "app/recording/ros_messages.hpp"

#include <stdexcept>

#include "app/robotd/base_io_loop.hpp"

namespace robot::app {

// Switched on, it is wanted whatever the devices: it feeds the obstacle stop, and a robot told to
// stop for obstacles must not start without the camera that sees them (the constructor refuses).
bool scene_reconstruction_wanted(const RobotConfig& cfg, const DeviceSet&) { return cfg.scene_reconstruction; }

std::unique_ptr<Pipeline> make_scene_reconstruction_pipeline(const PipelineContext& ctx) {
  return std::make_unique<SceneReconstructionPipeline>(ctx);
}

SceneReconstructionPipeline::SceneReconstructionPipeline(const PipelineContext& ctx) {
  const CameraSlot& mono = ctx.devices.mono;
  if (!mono.device)
    throw ConfigError("", 0, 0, "estimators.scene_reconstruction",
                      "the scene reconstruction feeds the obstacle stop and needs the mono camera (sensors.mono_camera), "
                      "which is disabled or absent");
  claim_reader(ctx, mono.device, "scene_reconstruction", "mono camera");
  SceneLoopParams p;
  p.odometry.wheel_radius_m = ctx.cfg.base.wheel_radius_m;
  p.odometry.wheel_separation_m = ctx.cfg.base.wheel_separation_m;
  const auto& start = ctx.cfg.sim.base.start;
  p.start = {start.x_m, start.y_m, start.yaw_rad};
  // The map around the start: 60 m x 12 m at 0.1 m.
  p.grid.min_x_m = start.x_m - 10;
  p.grid.min_y_m = start.y_m - 6;
  p.grid.cols = 600;
  p.grid.rows = 120;
  // The obstacle stop acts on this map, so a feature goes into it once it is triangulated: seen
  // 7 degrees apart (its first view and the current one), 4 updates and sigma < 0.05 m, and it
  // moves with its estimate from then on (SceneLoopParams::map_follows_estimates). The angle, not a
  // count of updates, is what keeps out the floor points of the start: from the short baselines
  // of the robot starting off, with the camera pitching as it accelerates, they stood 0.2-0.3 m
  // "high" with sigma 0.04 after 7 updates at 3-4.5 degrees and stopped it for good
  // (corridor_blocked seed 1 at 5 degrees; 6 and up pass). The count of 12 that kept them out
  // before mapped the corridor's walls too late: their features are lost after 1-6 updates as the
  // robot closes in on them (perspective), so a wall the drifting robot heads for entered the map
  // inside the stop distance (seed 1: 0.15 m left to the wall; now 0.31).
  p.reconstruction.map_min_updates = 4;
  p.reconstruction.map_min_parallax_deg = 7;
  // The corridor the footprint sweeps, with a margin for the odometry's drift since the frame.
  p.corridor_half_width_m = ctx.cfg.base.footprint_radius_m + 0.1;
  cloud_capacity_ = p.cloud_capacity;
  frame_bytes_ = static_cast<std::size_t>(mono.calibration.intrinsics.width) * static_cast<std::size_t>(mono.calibration.intrinsics.height);
  if (!ctx.base_io.add_wheel_feed(&wheel_q_)) throw std::runtime_error("scene_reconstruction: cannot subscribe to the wheels");
  loop_ = std::make_unique<SceneReconstructionLoop>(*mono.device, mono.calibration.intrinsics, mono.calibration.base_to_optical, p,
                                                     wheel_q_, obstacles_);
  if (ctx.cfg.obstacle_stop) {
    hal::Mailbox<control::ObstacleAhead>* feed = ctx.obstacles.claim("scene_reconstruction");
    if (!feed) throw std::runtime_error("scene_reconstruction: another pipeline already feeds the obstacle stop");
    loop_->set_obstacle_feed(feed, ctx.cfg.base.footprint_radius_m);
  }
  // Frame-driven: polled at twice the frame rate, so that a frame waits at most half a period.
  runner_ = std::make_unique<runtime::LoopRunner>(*loop_, pipeline_loop_config(ctx.cfg, "scene_reconstruction", 2.0 * mono.rate_hz, false));
}

std::string SceneReconstructionPipeline::attach_recording(PipelineRecording& rec) {
  if (record_pool_.configure(8, frame_bytes_) != hal::Status::Ok) return "cannot allocate the mono camera's recording pool";
  loop_->set_recording_pool(&record_pool_);
  rec.take_camera_frames_from(PipelineRecording::Camera::Mono, record_pool_);
  grid_ = loop_->map().params();
  if (map_pool_.configure(2, static_cast<std::size_t>(grid_.cols) * static_cast<std::size_t>(grid_.rows)) != hal::Status::Ok)
    return "cannot allocate the obstacle map's recording pool";
  loop_->set_map_feed(&map_pool_, 1'000'000'000);
  // The points twice a second of frame time: the newest cloud_capacity converged points, so a
  // message stays under 64 KB (a mono image is 300 KB, 15 of them a second).
  if (cloud_pool_.configure(2, cloud_capacity_ * sizeof(CloudPoint)) != hal::Status::Ok)
    return "cannot allocate the reconstructed points' recording pool";
  loop_->set_cloud_feed(&cloud_pool_, 500'000'000);
  rec.add_source(*this);
  return {};
}

void SceneReconstructionPipeline::open(RecordingChannels& rec) {
  map_ch_ = rec.add_channel(recording::kOccupancyGridSchema, "/scene_reconstruction/obstacle_map");
  cloud_ch_ = rec.add_channel(recording::kPointCloud2Schema, "/scene_reconstruction/points");
}

void SceneReconstructionPipeline::drain(RecordingChannels& rec) noexcept {
  for (hal::ImagePool::Lease m = map_pool_.acquire_oldest(); m.valid(); m = map_pool_.acquire_oldest()) {
    recording::GridInfo info{grid_.resolution_m, static_cast<std::uint32_t>(grid_.cols), static_cast<std::uint32_t>(grid_.rows),
                             grid_.min_x_m, grid_.min_y_m};
    recording::encode_occupancy_grid(rec.buffer(), m.meta().timestamp_ns, "odom", info, reinterpret_cast<const std::int8_t*>(m.bytes()));
    rec.write(map_ch_, m.meta().timestamp_ns);
  }
  static constexpr recording::PointField kFields[] = {{"x", 0, recording::kPointFieldFloat32},
                                                      {"y", 4, recording::kPointFieldFloat32},
                                                      {"z", 8, recording::kPointFieldFloat32},
                                                      {"intensity", 12, recording::kPointFieldFloat32}};
  for (hal::ImagePool::Lease c = cloud_pool_.acquire_oldest(); c.valid(); c = cloud_pool_.acquire_oldest()) {
    recording::encode_point_cloud2(rec.buffer(), c.meta().timestamp_ns, "odom", kFields, 4, sizeof(CloudPoint),
                                   static_cast<std::uint32_t>(c.meta().image.width), c.bytes());
    rec.write(cloud_ch_, c.meta().timestamp_ns);
  }
}

void SceneReconstructionPipeline::report(JsonWriter& j, const ReportView&) const {
  ObstacleReport o;
  if (!obstacles_.read(o) && o.frames == 0) {
    j.null("scene_reconstruction");
    return;
  }
  j.begin_object("scene_reconstruction");
  j.value("frames", o.frames);
  j.value("map_points", o.map_points);
  j.value("tracked_last_frame", o.tracked);
  j.value("healthy", o.healthy);
  j.value("mean_tracked_per_frame", o.mean_tracked);
  j.value("unhealthy_frames", o.unhealthy_frames);
  j.value("odometry_heading_correction_deg", o.heading_correction_rad * 180.0 / M_PI);
  if (o.nearest.found) {
    j.value("nearest_obstacle_m", o.nearest.distance_m);
    j.begin_object("nearest_obstacle");  // where the last frame put it (odom frame)
    j.value("x_m", o.nearest.x_m);
    j.value("y_m", o.nearest.y_m);
    j.value("height_m", o.nearest.height_m);
    j.end_object();
  } else {
    j.null("nearest_obstacle_m");
    j.null("nearest_obstacle");
  }
  j.end_object();
}

}  // namespace robot::app
