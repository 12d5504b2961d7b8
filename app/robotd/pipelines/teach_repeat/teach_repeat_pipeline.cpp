#include "app/robotd/pipelines/teach_repeat/teach_repeat_pipeline.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "app/config/config_error.hpp"
#include "app/path_following/map_directory.hpp"

namespace robot::app {

bool teach_repeat_wanted(const RobotConfig& cfg, const DeviceSet&) {
  return !cfg.teach_map_dir.empty() || !cfg.repeat_map_dir.empty();
}

std::unique_ptr<Pipeline> make_teach_repeat_pipeline(const PipelineContext& ctx) {
  return std::make_unique<TeachRepeatPipeline>(ctx);
}

namespace {

path_following::PinholeCamera pinhole(const render::CameraIntrinsics& k) { return {k.width, k.height, k.fx, k.fy, k.cx, k.cy}; }

// Distance from p to the polyline's segments [from, to).
double distance_to_path(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p, std::size_t from, std::size_t to,
                        std::size_t& nearest) {
  double best = INFINITY;
  for (std::size_t i = std::max<std::size_t>(from, 1); i < std::min(to, path.size()); ++i) {
    const Eigen::Vector2d a = path[i - 1], d = path[i] - a;
    const double l2 = d.squaredNorm();
    const double s = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double e = (a + s * d - p).norm();
    if (e < best) {
      best = e;
      nearest = i;
    }
  }
  return best;
}

}  // namespace

TeachRepeatPipeline::TeachRepeatPipeline(const PipelineContext& ctx) {
  const CameraSlot& fwd = ctx.devices.forward;
  teach_ = !ctx.cfg.teach_map_dir.empty();
  truth_ = ctx.truth_trajectory;
  dir_ = teach_ ? ctx.cfg.teach_map_dir : ctx.cfg.repeat_map_dir;
  const char* flag = teach_ ? "--teach" : "--repeat";
  if (!fwd.device) throw ConfigError(dir_, 0, 0, flag, "visual teach and repeat needs the forward camera (sensors.forward_camera)");
  claim_reader(ctx, fwd.device, "teach_repeat", "forward camera");
  frame_bytes_ = static_cast<std::size_t>(fwd.calibration.intrinsics.width) * static_cast<std::size_t>(fwd.calibration.intrinsics.height);
  const path_following::PinholeCamera cam = pinhole(fwd.calibration.intrinsics);
  if (teach_) {
    if (const std::string err = check_map_directory_writable(dir_); !err.empty()) throw ConfigError(dir_, 0, 0, flag, err);
    teach_loop_ = std::make_unique<TeachLoop>(*fwd.device, cam, status_);
    runner_ = std::make_unique<runtime::LoopRunner>(*teach_loop_, pipeline_loop_config(ctx.cfg, "teach_repeat", 2.0 * fwd.rate_hz, false));
    if (ctx.sim_world && !ctx.cfg.waypoints.empty()) {
      // Simulation: the teacher drives the scenario's route by sight (truth_driver.hpp).
      hal::Mailbox<SteeringCommand>* steering = ctx.steering.claim("teach_repeat");
      if (!steering)
        throw ConfigError(dir_, 0, 0, flag, "another pipeline (" + ctx.steering.owner() + ") already steers the robot");
      const double rate_hz = ctx.cfg.control_loop.rate_hz;
      driver_ = std::make_unique<TruthDriver>(ctx.sim_world->add_truth_subscriber(), *steering, ctx.cfg.waypoints, ctx.cfg.mission,
                                              ctx.cfg.gains, ctx.cfg.limits, rate_hz);
      driver_runner_ = std::make_unique<runtime::LoopRunner>(*driver_, pipeline_loop_config(ctx.cfg, "teach_driver", rate_hz, false));
    }
    return;
  }
  const std::string err = read_map_directory(dir_, map_);
  if (!err.empty()) throw ConfigError(dir_, 0, 0, flag, err);
  if (map_.camera.width != cam.width || map_.camera.height != cam.height)
    throw ConfigError(dir_, 0, 0, flag, "the map was taught with a " + std::to_string(map_.camera.width) + " x " +
                                            std::to_string(map_.camera.height) + " camera, the forward camera is " +
                                            std::to_string(cam.width) + " x " + std::to_string(cam.height));
  map_bytes_ = map_directory_bytes(dir_);
  hal::Mailbox<SteeringCommand>* steering = ctx.steering.claim("teach_repeat");
  if (!steering)
    throw ConfigError(dir_, 0, 0, flag, "another pipeline (" + ctx.steering.owner() + ") already steers the robot");
  control::ImageSteeringParams sp;
  // Cruise at 90 % of the robot's speed limit (the controller's shaping then never clips it):
  // 0.9 m/s on the 1 m/s route of teach_repeat_repeat; turns are driven at turn_speed_mps.
  sp.cruise_speed_mps = 0.9 * ctx.cfg.limits.max_speed_mps;
  repeat_loop_ = std::make_unique<RepeatLoop>(*fwd.device, map_, path_following::RepeatParams{}, sp, *steering, status_);
  runner_ = std::make_unique<runtime::LoopRunner>(*repeat_loop_, pipeline_loop_config(ctx.cfg, "teach_repeat", 2.0 * fwd.rate_hz, false));
}

TeachRepeatPipeline::~TeachRepeatPipeline() {
  if (teach_ && !map_written_) {
    write_teach_map(truth_);  // the loops have stopped: the log is no longer written
    if (!map_error_.empty()) std::fprintf(stderr, "robotd: teach: %s\n", map_error_.c_str());
  }
}

std::string TeachRepeatPipeline::attach_recording(PipelineRecording& rec) {
  if (record_pool_.configure(8, frame_bytes_) != hal::Status::Ok) return "cannot allocate the forward camera's recording pool";
  if (teach_loop_) teach_loop_->set_recording_pool(&record_pool_);
  if (repeat_loop_) repeat_loop_->set_recording_pool(&record_pool_);
  rec.take_camera_frames_from(PipelineRecording::Camera::Forward, record_pool_);
  return {};
}

void TeachRepeatPipeline::write_teach_map(const TrajectoryLog* truth) const {
  map_written_ = true;
  path_following::MapBuilder& b = teach_loop_->builder();
  b.finish();
  path_following::KeyImageMap& map = b.map();
  if (map.keys.size() < 2) {
    map_error_ = "fewer than two key images were taken (did the robot move?): no map written to " + dir_;
    return;
  }
  if (truth && truth->size() > 0) {
    // Evaluation only: where each key image was taken and the path driven, from the simulator.
    std::size_t j = 0;
    double units = 0, metres = 0;
    for (std::size_t k = 0; k < map.keys.size(); ++k) {
      path_following::KeyImage& key = map.keys[k];
      while (j + 1 < truth->size() && truth->at(j + 1).timestamp_ns <= key.timestamp_ns) ++j;
      const TrajectorySample& s = truth->at(j);
      if (!s.has_truth) continue;
      key.has_true_pose = true;
      key.true_x_m = s.true_x_m;
      key.true_y_m = s.true_y_m;
      key.true_yaw_rad = s.true_yaw_rad;
      if (k > 0 && map.keys[k - 1].has_true_pose) {
        metres += std::hypot(key.true_x_m - map.keys[k - 1].true_x_m, key.true_y_m - map.keys[k - 1].true_y_m);
        units += key.t_prev.norm();
      }
    }
    map.metres_per_unit = units > 0 ? metres / units : 0;
    Eigen::Vector2d last(NAN, NAN);
    for (std::size_t i = 0; i < truth->size(); ++i) {
      const TrajectorySample& s = truth->at(i);
      if (!s.has_truth) continue;
      const Eigen::Vector2d p(s.true_x_m, s.true_y_m);
      if (!std::isfinite(last.x()) || (p - last).norm() >= 0.1) {
        map.true_path.push_back(p);
        last = p;
      }
    }
  }
  map_error_ = write_map_directory(dir_, map);
  if (map_error_.empty()) written_bytes_ = map_directory_bytes(dir_);
}

void TeachRepeatPipeline::report(JsonWriter& j, const ReportView& view) const {
  status_.read(last_);
  if (teach_) {
    teach_report(j, view);
    j.null("repeat");
  } else {
    j.null("teach");
    repeat_report(j, view);
  }
}

void TeachRepeatPipeline::teach_report(JsonWriter& j, const ReportView& view) const {
  if (!map_written_) write_teach_map(view.trajectory);
  const path_following::KeyImageMap& map = teach_loop_->builder().map();
  double path_m = 0;
  for (std::size_t i = 1; i < map.true_path.size(); ++i) path_m += (map.true_path[i] - map.true_path[i - 1]).norm();
  j.begin_object("teach");
  j.value("map_dir", dir_);
  j.value("driven_by", driver_ ? "simulated_teacher_on_true_pose" : "waypoint_mission");
  j.value("map_written", map_error_.empty());
  if (!map_error_.empty()) j.value("map_error", map_error_);
  j.value("frames", last_.frames);
  j.value("key_images", static_cast<std::uint64_t>(map.keys.size()));
  std::size_t points = 0;
  for (const auto& s : map.segments) points += s.points.size();
  j.value("segment_points", static_cast<std::uint64_t>(points));
  const path_following::TeachStats& st = teach_loop_->builder().stats();
  j.value("failed_segments", st.failed_segments);
  j.value("rotation_segments", st.rotation_segments);
  std::size_t empty = 0;
  for (const auto& s : map.segments) empty += s.points.empty() ? 1 : 0;
  j.value("empty_segments", static_cast<std::uint64_t>(empty));
  j.begin_object("key_images_taken_for");
  j.value("survival", st.keys_for_survival);
  j.value("scale_change", st.keys_for_scale);
  j.value("reprojection_error", st.keys_for_reprojection);
  j.value("frame_limit", st.keys_for_frame_limit);
  j.end_object();
  j.value("bridged_frames", st.bridged_frames);
  j.value("keys_beyond_capacity", st.keys_beyond_capacity);
  j.value("mean_tracked_points", last_.frames > 0 ? static_cast<double>(last_.tracked_sum) / static_cast<double>(last_.frames) : 0.0);
  j.value("map_bytes", written_bytes_);
  if (path_m > 0) {
    j.value("path_length_m", path_m);
    j.value("map_bytes_per_km", static_cast<double>(written_bytes_) * 1000.0 / path_m);
    j.value("mean_key_image_spacing_m", path_m / static_cast<double>(std::max<std::size_t>(map.keys.size() - 1, 1)));
  } else {
    j.null("path_length_m");
    j.null("map_bytes_per_km");
    j.null("mean_key_image_spacing_m");
  }
  j.end_object();
}

void TeachRepeatPipeline::repeat_report(JsonWriter& j, const ReportView& view) const {
  const int nseg = static_cast<int>(map_.segments.size());
  j.begin_object("repeat");
  j.value("map_dir", dir_);
  j.value("frames", last_.frames);
  j.value("localised_frames", last_.localised_frames);
  j.value("key_images", static_cast<std::uint64_t>(map_.keys.size()));
  j.value("current_node", last_.prev_node);
  j.value("next_node", last_.next_node);
  j.value("tracked_points", last_.tracked_points);
  j.value("mean_tracked_points", last_.frames > 0 ? static_cast<double>(last_.tracked_sum) / static_cast<double>(last_.frames) : 0.0);
  j.value("goal_reached", last_.done);
  const double done_fraction =
      last_.done ? 1.0 : (last_.prev_node >= 0 ? std::clamp((last_.prev_node + std::clamp(last_.progress, 0.0, 1.0)) / nseg, 0.0, 1.0) : 0.0);
  j.value("completed_fraction", done_fraction);
  j.value("interventions", last_.interventions);
  j.value("relocalisations", last_.relocalisations);
  double path_m = 0;
  for (std::size_t i = 1; i < map_.true_path.size(); ++i) path_m += (map_.true_path[i] - map_.true_path[i - 1]).norm();
  if (path_m > 0) j.value("map_bytes_per_km", static_cast<double>(map_bytes_) * 1000.0 / path_m);
  else j.null("map_bytes_per_km");
  // Simulation: the true path against the taught one, from the first frame to the goal.
  // The error is taken against the stretch of the path the run has reached (a window that moves
  // along it from the start), not the nearest of all: on a loop the route's end passes its start,
  // and the start offset would otherwise be measured against the last leg.
  double ss = 0, mx = 0, n = 0, start_err = NAN;
  if (view.trajectory && map_.true_path.size() >= 2) {
    std::size_t at = 1;
    bool first = true;
    for (std::size_t i = 0; i < view.trajectory->size(); ++i) {
      const TrajectorySample& s = view.trajectory->at(i);
      if (!s.has_truth || (last_.done_ns >= 0 && s.timestamp_ns > last_.done_ns)) continue;
      // Path points are ~0.1 m apart: the first 5 m for the start, then 2 m back to 6 m ahead.
      const std::size_t from = first ? 1 : (at > 20 ? at - 20 : 1), to = first ? 51 : at + 60;
      first = false;
      const double e = distance_to_path(map_.true_path, {s.true_x_m, s.true_y_m}, from, to, at);
      if (!std::isfinite(start_err)) start_err = e;
      ss += e * e;
      mx = std::max(mx, e);
      n += 1;
    }
  }
  if (n > 0) {
    j.value("lateral_rms_m", std::sqrt(ss / n));
    j.value("lateral_max_m", mx);
    j.value("lateral_start_m", start_err);
  } else {
    j.null("lateral_rms_m");
    j.null("lateral_max_m");
    j.null("lateral_start_m");
  }
  j.end_object();
}

}  // namespace robot::app
