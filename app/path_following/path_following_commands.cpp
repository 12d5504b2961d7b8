#include "app/path_following/path_following_commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/path_following/frame_source.hpp"
#include "app/path_following/image_sequence.hpp"
#include "app/path_following/map_directory.hpp"
#include "app/path_following/map_plot.hpp"
#include "app/report/json_writer.hpp"
#include "control/image_based_steering.hpp"
#include "estimation/path_following/map_builder.hpp"
#include "estimation/path_following/relative_pose.hpp"
#include "estimation/path_following/route_follower.hpp"

namespace robot::app {

namespace {

struct Args {
  std::string input, map_dir, calib, plot, topic = FrameSource::kDefaultTopic;
  bool json = false;
  int start_node = -1;
  double hfov_deg = 70;
};

int usage_error(const char* cmd, const std::string& what) {
  std::fprintf(stderr, "robot %s: %s\n", cmd, what.c_str());
  return 2;
}

bool parse(const char* cmd, int argc, char** argv, Args& a, std::string& err) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return err = s + " needs a value", false;
      dst = argv[++i];
      return true;
    };
    std::string v;
    if (s == "--json") a.json = true;
    else if (s == "--map") { if (!value(a.map_dir)) return false; }
    else if (s == "--calib") { if (!value(a.calib)) return false; }
    else if (s == "--plot") { if (!value(a.plot)) return false; }
    else if (s == "--topic") { if (!value(a.topic)) return false; }
    else if (s == "--start-node") {
      if (!value(v)) return false;
      char* end = nullptr;
      a.start_node = static_cast<int>(std::strtol(v.c_str(), &end, 10));
      if (*end != 0 || a.start_node < 0) return err = "--start-node takes a key-image index", false;
    } else if (s == "--hfov-deg") {
      if (!value(v)) return false;
      a.hfov_deg = std::atof(v.c_str());
      if (!(a.hfov_deg > 1 && a.hfov_deg < 179)) return err = "--hfov-deg out of range", false;
    } else if (!s.empty() && s[0] == '-') return err = "unknown option " + s, false;
    else if (a.input.empty()) a.input = s;
    else return err = "unexpected argument " + s, false;
  }
  (void)cmd;
  return true;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

path_following::TeachParams teach_params_for(const path_following::PinholeCamera& cam) {
  path_following::TeachParams p;
  p.solver = &path_following::estimate_relative_pose;  // OpenCV's 5-point (robotd: the 8-point)
  p.max_key_images = 16;  // offline: no real-time loop to keep free of allocation, so little preallocated
  if (cam.width > 640) {  // a pyramid deep enough for the motion of a large image
    p.pyramid_levels = 4;
    p.tracker.levels = 4;
  }
  return p;
}

path_following::RepeatParams repeat_params_for(const path_following::PinholeCamera& cam) {
  path_following::RepeatParams p;
  if (cam.width > 640) {
    p.pyramid_levels = 4;
    p.tracker.levels = 4;
  }
  return p;
}

std::string run_teach(const std::string& images, const std::string& calib, double hfov_deg, const std::string& map_dir, TeachRun& out,
                      bool& input_error, const std::string& topic) {
  input_error = true;
  FrameSource src;
  std::string err;
  if (!(err = src.open(images, topic)).empty()) return err;
  if (!(err = check_map_directory_writable(map_dir)).empty()) return err;
  path_following::PinholeCamera cam;
  if (!calib.empty()) {
    if (!(err = read_kitti_camera(calib, src.width(), src.height(), cam)).empty()) return err;
  } else if (src.recorded_camera()) {
    cam = *src.recorded_camera();
  } else {
    cam = {src.width(), src.height(), 0, 0, 0.5 * (src.width() - 1), 0.5 * (src.height() - 1)};
    cam.fx = cam.fy = 0.5 * src.width() / std::tan(0.5 * hfov_deg * M_PI / 180);
  }
  path_following::MapBuilder builder;
  builder.configure(cam, teach_params_for(cam));
  std::vector<double> ms;
  err = src.for_each([&](const SourceFrame& f) {
    const auto t0 = std::chrono::steady_clock::now();
    builder.step(f.pixels, f.stride, static_cast<std::int64_t>(f.index), f.stamp_ns);
    ms.push_back(ms_since(t0));
    return std::string();
  });
  if (!err.empty()) return err;
  builder.finish();
  out.frames = static_cast<int>(src.frames());
  out.map = std::move(builder.map());
  if (out.map.keys.size() < 2) return images + ": the sequence gave fewer than two key images (no motion?)";
  input_error = false;
  if (!(err = write_map_directory(map_dir, out.map)).empty()) return err;
  out.segment_points = 0;
  for (const auto& s : out.map.segments) out.segment_points += s.points.size();
  out.failed_segments = builder.stats().failed_segments;
  out.mean_tracked_points = static_cast<double>(builder.stats().tracked_sum) / static_cast<double>(src.frames());
  out.ms_per_frame = median(ms);
  out.map_bytes = map_directory_bytes(map_dir);
  return {};
}

int teach_command(int argc, char** argv) {
  Args a;
  std::string err;
  if (!parse("teach", argc, argv, a, err)) return usage_error("teach", err);
  if (a.input.empty() || a.map_dir.empty()) return usage_error("teach", "usage: robot teach IMAGES_OR_MCAP --map DIR [--calib FILE] [--topic T] [--hfov-deg D] [--json]");
  TeachRun r;
  bool input_error = true;
  if (!(err = run_teach(a.input, a.calib, a.hfov_deg, a.map_dir, r, input_error, a.topic)).empty()) {
    std::fprintf(stderr, "robot teach: %s\n", err.c_str());
    return input_error ? 2 : 1;
  }
  std::printf("robot teach: %d frames, %zu key images, %zu segment points (%.0f per segment), %d segments without geometry, "
              "%.1f ms per frame; map in %s (%llu bytes)\n",
              r.frames, r.map.keys.size(), r.segment_points, static_cast<double>(r.segment_points) / static_cast<double>(r.map.segments.size()),
              r.failed_segments, r.ms_per_frame, a.map_dir.c_str(), static_cast<unsigned long long>(r.map_bytes));
  if (a.json) {
    JsonWriter j;
    j.begin_object().value("frames", r.frames).value("key_images", static_cast<std::uint64_t>(r.map.keys.size()))
        .value("segment_points", static_cast<std::uint64_t>(r.segment_points)).value("failed_segments", r.failed_segments)
        .value("map_bytes", r.map_bytes).value("ms_per_frame", r.ms_per_frame).value("mean_tracked_points", r.mean_tracked_points);
    j.begin_array("key_frame_index");
    for (const auto& k : r.map.keys) j.value(nullptr, k.frame_index);
    j.end_array().end_object();
    std::printf("%s\n", j.line().c_str());
  }
  return 0;
}

std::string run_repeat(const std::string& images, const std::string& map_dir, int start_node, RepeatRun& out, const std::string& topic) {
  path_following::KeyImageMap map;
  std::string err;
  if (!(err = read_map_directory(map_dir, map)).empty()) return err;
  FrameSource src;
  if (!(err = src.open(images, topic)).empty()) return err;
  if (src.width() != map.camera.width || src.height() != map.camera.height)
    return images + ": " + std::to_string(src.width()) + " x " + std::to_string(src.height()) + " images, the map's camera is " +
           std::to_string(map.camera.width) + " x " + std::to_string(map.camera.height);
  if (start_node >= static_cast<int>(map.segments.size()))
    return "--start-node " + std::to_string(start_node) + " is beyond the map's last segment (" + std::to_string(map.segments.size() - 1) + ")";
  path_following::RepeatParams rp = repeat_params_for(map.camera);
  rp.start_node = start_node;
  path_following::RouteFollower follower;
  follower.configure(map, rp);
  const control::ImageSteeringParams sp;
  std::vector<double> ms;
  double tracked_sum = 0;
  out = {};
  out.key_images = map.keys.size();
  std::int64_t last_stamp = -1;
  err = src.for_each([&](const SourceFrame& fr) {
    const auto t0 = std::chrono::steady_clock::now();
    const path_following::RepeatOutput& o = follower.step(fr.pixels, fr.stride);
    ms.push_back(ms_since(t0));
    // The feed-forward is per frame: the frame rate from the stamps (a folder's are 10 frames/s).
    const double rate_hz = last_stamp >= 0 && fr.stamp_ns > last_stamp ? 1e9 / static_cast<double>(fr.stamp_ns - last_stamp) : 10.0;
    last_stamp = fr.stamp_ns;
    control::ImageSteeringInput in;
    in.localised = o.state == path_following::RepeatState::Tracking;
    in.goal_reached = o.state == path_following::RepeatState::GoalReached;
    in.centroid_error_px = o.centroid_error_px;
    in.feed_forward_radps = o.turn_per_frame_rad * rate_hz;
    in.turn_ahead_rad = o.turn_ahead_rad;
    in.lateral_over_lookahead = o.lateral_over_lookahead;
    in.turn_on_spot = o.turn_on_spot;
    in.fx_px = map.camera.fx;
    const control::ImageSteeringCommand c = control::image_based_steering(sp, in);
    RepeatFrame f;
    f.frame = static_cast<int>(fr.index);
    f.stamp_ns = fr.stamp_ns;
    f.state = path_following::to_string(o.state);
    f.localised = o.state == path_following::RepeatState::Tracking || o.state == path_following::RepeatState::GoalReached;
    if (f.localised) {
      f.prev_node = o.prev_node;
      f.next_node = o.next_node;
      f.prev_frame = map.keys[static_cast<std::size_t>(o.prev_node)].frame_index;
      f.next_frame = map.keys[static_cast<std::size_t>(o.next_node)].frame_index;
    }
    f.tracked_points = o.tracked_points;
    f.inliers = o.inliers;
    f.progress = o.progress;
    f.steering_rad = c.steering_rad;
    f.relocalised = o.relocalised;
    out.localised_frames += f.localised ? 1 : 0;
    tracked_sum += o.tracked_points;
    out.per_frame.push_back(f);
    return std::string();
  });
  if (!err.empty()) return err;
  out.mean_tracked_points = tracked_sum / static_cast<double>(src.frames());
  out.ms_per_frame = median(ms);
  return {};
}

int repeat_command(int argc, char** argv) {
  Args a;
  std::string err;
  if (!parse("repeat", argc, argv, a, err)) return usage_error("repeat", err);
  if (a.input.empty() || a.map_dir.empty()) return usage_error("repeat", "usage: robot repeat IMAGES_OR_MCAP --map DIR [--start-node N] [--topic T] [--json]");
  RepeatRun r;
  if (!(err = run_repeat(a.input, a.map_dir, a.start_node, r, a.topic)).empty()) return usage_error("repeat", err);
  std::printf("robot repeat: %zu frames, %d localised, %.0f points tracked per frame, %.1f ms per frame\n", r.per_frame.size(),
              r.localised_frames, r.mean_tracked_points, r.ms_per_frame);
  if (a.json) {
    JsonWriter j;
    j.begin_object().value("frames", static_cast<std::uint64_t>(r.per_frame.size())).value("localised_frames", r.localised_frames)
        .value("key_images", static_cast<std::uint64_t>(r.key_images)).value("mean_tracked_points", r.mean_tracked_points)
        .value("ms_per_frame", r.ms_per_frame);
    j.begin_array("per_frame");
    for (const RepeatFrame& f : r.per_frame) {
      j.begin_object().value("frame", f.frame).value("t_s", 1e-9 * static_cast<double>(f.stamp_ns)).value("state", f.state);
      if (f.localised) {
        j.value("prev_node", f.prev_node).value("next_node", f.next_node).value("prev_frame", f.prev_frame).value("next_frame", f.next_frame);
      } else {
        j.null("prev_node").null("next_node");
      }
      j.value("tracked_points", f.tracked_points).value("inliers", f.inliers).value("progress", f.progress)
          .value("steering_rad", f.steering_rad).value("relocalised", f.relocalised).end_object();
    }
    j.end_array().end_object();
    std::printf("%s\n", j.line().c_str());
  }
  return 0;
}

int map_info_command(int argc, char** argv) {
  Args a;
  std::string err;
  if (!parse("map-info", argc, argv, a, err)) return usage_error("map-info", err);
  if (a.input.empty()) return usage_error("map-info", "usage: robot map-info DIR [--plot OUT.png] [--json]");
  path_following::KeyImageMap map;
  if (!(err = read_map_directory(a.input, map)).empty()) return usage_error("map-info", err);
  double length = 0;
  std::size_t points = 0;
  for (std::size_t k = 1; k < map.keys.size(); ++k) length += map.keys[k].t_prev.norm();
  for (const auto& s : map.segments) points += s.points.size();
  const std::uint64_t bytes = map_directory_bytes(a.input);
  const double metres = map.metres_per_unit > 0 ? length * map.metres_per_unit : NAN;
  if (!a.plot.empty() && !(err = plot_map(map, a.plot)).empty()) {
    std::fprintf(stderr, "robot map-info: %s\n", err.c_str());
    return 1;
  }
  std::printf("%s: %zu key images (frames %lld to %lld), %zu points, path %.2f map units%s, %llu bytes on disk, camera %d x %d fx %.1f\n",
              a.input.c_str(), map.keys.size(), static_cast<long long>(map.keys.front().frame_index),
              static_cast<long long>(map.keys.back().frame_index), points, length,
              std::isfinite(metres) ? (" (" + std::to_string(metres) + " m)").c_str() : "", static_cast<unsigned long long>(bytes),
              map.camera.width, map.camera.height, map.camera.fx);
  if (a.json) {
    JsonWriter j;
    j.begin_object().value("key_images", static_cast<std::uint64_t>(map.keys.size())).value("points", static_cast<std::uint64_t>(points))
        .value("path_length_units", length).value("path_length_m", metres).value("map_bytes", bytes)
        .value("map_bytes_per_km", std::isfinite(metres) && metres > 0 ? static_cast<double>(bytes) * 1000.0 / metres : NAN);
    j.begin_array("key_frame_index");
    for (const auto& k : map.keys) j.value(nullptr, k.frame_index);
    j.end_array().end_object();
    std::printf("%s\n", j.line().c_str());
  }
  return 0;
}

}  // namespace robot::app
