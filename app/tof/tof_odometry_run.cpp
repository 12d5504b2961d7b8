#include "app/tof/tof_odometry_run.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/report/json_writer.hpp"

namespace robot::app {

namespace rec = robot::recording;

namespace {
TrackMetrics metrics(const std::vector<TrackPoint>& track, tof::PlanarPose TrackPoint::*which) {
  TrackMetrics m;
  if (track.empty()) return m;
  double sum2 = 0, yaw2 = 0;
  for (const TrackPoint& p : track) {
    const tof::PlanarPose& e = p.*which;
    const double d = std::hypot(e.x_m - p.truth.x_m, e.y_m - p.truth.y_m);
    const double dy = std::remainder(e.yaw_rad - p.truth.yaw_rad, 2 * M_PI);
    sum2 += d * d;
    yaw2 += dy * dy;
    m.max_error_m = std::max(m.max_error_m, d);
  }
  const double n = static_cast<double>(track.size());
  m.ate_m = std::sqrt(sum2 / n);
  m.yaw_rms_deg = std::sqrt(yaw2 / n) * 180 / M_PI;
  const TrackPoint& last = track.back();
  const tof::PlanarPose& e = last.*which;
  m.final_error_m = std::hypot(e.x_m - last.truth.x_m, e.y_m - last.truth.y_m);
  m.yaw_error_deg = std::abs(std::remainder(e.yaw_rad - last.truth.yaw_rad, 2 * M_PI)) * 180 / M_PI;
  return m;
}

double round_to(double v, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::round(v * f) / f;
}

void metrics_json(JsonWriter& j, const char* key, const TrackMetrics& m) {
  j.begin_object(key);
  j.value("ate_m", round_to(m.ate_m, 5));
  j.value("final_error_m", round_to(m.final_error_m, 5));
  j.value("max_error_m", round_to(m.max_error_m, 5));
  j.value("yaw_error_deg", round_to(m.yaw_error_deg, 4));
  j.value("yaw_rms_deg", round_to(m.yaw_rms_deg, 4));
  j.end_object();
}

// A ToF frame from its two images (same stamp): depth 32FC1 and amplitude 16UC1, copied out of the
// CDR buffer (whose rows need not be aligned for float access).
struct FrameBuffers {
  std::vector<float> depth;
  std::vector<std::uint16_t> amp;
  std::int64_t depth_ns = -1, amp_ns = -1;
};
}  // namespace

std::string run_tof_odometry(const TofRecording& recording, const TofRunOptions& opt, TofRunResult& out) {
  out = TofRunResult{};
  tof::TofOdometryParams p;
  p.intrinsics = recording.intrinsics;
  p.base_to_optical = recording.base_to_tof;
  p.base_to_imu = recording.base_to_imu;
  p.use_wheels = opt.use_wheels;
  p.use_camera = opt.use_camera;
  p.wheel_radius_m = opt.wheel_radius_m;
  p.wheel_separation_m = opt.wheel_separation_m;
  tof::TofOdometry odo;
  odo.configure(p);
  // Two more filter configurations on the same registrations, for comparison.
  tof::TofOdometryParams p_no_wheels = p, p_no_camera = p;
  p_no_wheels.use_wheels = false;
  p_no_camera.use_camera = false;
  p_no_camera.use_wheels = true;
  tof::TofOdometry odo_imu_camera, odo_imu_wheels;
  odo_imu_camera.configure(p_no_wheels);
  odo_imu_wheels.configure(p_no_camera);
  tof::TofOdometry* all[3] = {&odo, &odo_imu_camera, &odo_imu_wheels};

  const int w = recording.intrinsics.width, h = recording.intrinsics.height;
  FrameBuffers fb;
  fb.depth.resize(static_cast<std::size_t>(w * h));
  fb.amp.resize(static_cast<std::size_t>(w * h));
  std::size_t imu_i = 0, wheel_i = 0;
  bool started = false;
  std::vector<double> ms;
  auto next_imu = [&](tof::TofOdometry& o) {  // the sample whose interval holds what comes next
    if (imu_i < recording.imu.size()) o.next_imu(recording.imu[imu_i]);
  };
  auto feed_until = [&](std::int64_t t) {  // IMU and wheel samples merged in time order
    for (;;) {
      const bool imu = imu_i < recording.imu.size() && recording.imu[imu_i].timestamp_ns <= t;
      const bool wheel = wheel_i < recording.wheels.size() && recording.wheels[wheel_i].timestamp_ns <= t;
      if (!imu && !wheel) break;
      if (imu && (!wheel || recording.imu[imu_i].timestamp_ns <= recording.wheels[wheel_i].timestamp_ns)) {
        for (tof::TofOdometry* o : all) o->on_imu(recording.imu[imu_i]);
        ++imu_i;
      } else {
        for (tof::TofOdometry* o : all) next_imu(*o);
        for (tof::TofOdometry* o : all) o->on_wheels(recording.wheels[wheel_i]);
        ++wheel_i;
      }
    }
    for (tof::TofOdometry* o : all) next_imu(*o);  // for the frame at t
  };
  auto process = [&](std::int64_t t) {
    TruthPose gt;
    if (!truth_at(recording.truth, t, gt)) return;  // outside ground truth: nothing to compare with
    if (!started) {
      // Both tracks start where the robot truly is at the first frame; the filter sees only what
      // happens from then on (earlier IMU and wheel samples are skipped).
      for (tof::TofOdometry* o : all) o->reset({gt.x_m, gt.y_m, gt.yaw_rad}, t);
      while (imu_i < recording.imu.size() && recording.imu[imu_i].timestamp_ns <= t) ++imu_i;
      while (wheel_i < recording.wheels.size() && recording.wheels[wheel_i].timestamp_ns < t) ++wheel_i;
      started = true;
    }
    feed_until(t);
    hal::TofFrame f;
    f.timestamp_ns = t;
    f.depth_m = {reinterpret_cast<std::uint8_t*>(fb.depth.data()), w, h, w * 4, hal::PixelFormat::Float32};
    f.amplitude = {reinterpret_cast<std::uint8_t*>(fb.amp.data()), w, h, w * 2, hal::PixelFormat::Mono16};
    const auto t0 = std::chrono::steady_clock::now();
    const tof::TofMotion& m = odo.on_tof(f);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    odo_imu_camera.on_motion(odo.last_planar_motion());
    odo_imu_wheels.on_motion(odo.last_planar_motion());
    TrackPoint tp;
    tp.t_ns = t;
    tp.truth = {gt.x_m, gt.y_m, gt.yaw_rad};
    tp.camera = odo.camera_only_pose();
    tp.fused = odo.fused_pose();
    tp.imu_camera = odo_imu_camera.fused_pose();
    tp.imu_wheels = odo_imu_wheels.fused_pose();
    tp.fused_cov = odo.fused_covariance_xy_yaw();
    tp.registration_valid = m.valid();
    tp.has_previous = m.has_previous;
    tp.status = static_cast<int>(m.registration.status);
    tp.features = m.features;
    tp.matches = m.matches;
    tp.pairs = m.pairs_3d;
    tp.inliers = m.registration.inliers;
    tp.rms_m = m.registration.rms_m;
    tp.dx_m = m.planar.dx_m;
    tp.dy_m = m.planar.dy_m;
    tp.dyaw_rad = m.planar.dyaw_rad;
    out.track.push_back(tp);
  };

  rec::McapReader reader;
  std::string err = reader.open(recording.path);
  if (!err.empty()) return err;
  err = reader.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    const bool is_depth = topic == "/tof/depth", is_amp = topic == "/tof/amplitude";
    if (!is_depth && !is_amp) return true;
    std::int64_t stamp = 0;
    std::uint32_t iw = 0, ih = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    const bool ok = rec::decode_image(m.data, m.size, stamp, iw, ih, enc, step, px) && static_cast<int>(iw) == w &&
                    static_cast<int>(ih) == h && enc == (is_depth ? "32FC1" : "16UC1") && step == iw * (is_depth ? 4u : 2u);
    if (!ok) {
      ++out.malformed_frames;
      return true;
    }
    if (is_depth) {
      std::memcpy(fb.depth.data(), px, fb.depth.size() * sizeof(float));
      fb.depth_ns = stamp;
    } else {
      std::memcpy(fb.amp.data(), px, fb.amp.size() * sizeof(std::uint16_t));
      fb.amp_ns = stamp;
    }
    if (fb.depth_ns == fb.amp_ns && fb.depth_ns >= 0) {
      process(fb.depth_ns);
      fb.depth_ns = fb.amp_ns = -1;
    }
    return true;
  });
  if (!err.empty()) return err;
  if (out.track.empty()) return recording.path + ": no ToF frame within the ground truth's time range";
  out.counters = odo.counters();
  out.camera_only = metrics(out.track, &TrackPoint::camera);
  out.fused = metrics(out.track, &TrackPoint::fused);
  out.imu_camera = metrics(out.track, &TrackPoint::imu_camera);
  out.imu_wheels = metrics(out.track, &TrackPoint::imu_wheels);
  out.duration_s = static_cast<double>(out.track.back().t_ns - out.track.front().t_ns) * 1e-9;
  const Eigen::Matrix3d& c = out.track.back().fused_cov;
  out.fused_final_sigma_m = std::sqrt(std::max(0.0, c(0, 0) + c(1, 1)));
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  out.ms_per_frame_median = sorted[sorted.size() / 2];
  out.ms_per_frame_p95 = sorted[std::min(sorted.size() - 1, sorted.size() * 95 / 100)];
  double sum = 0;
  for (double v : ms) sum += v;
  out.ms_per_frame_mean = sum / static_cast<double>(ms.size());
  return {};
}

std::string tof_run_json(const TofRecording& rec, const TofRunResult& r) {
  JsonWriter j;
  j.begin_object();
  j.value("file", rec.path);
  j.value("frames", r.counters.frames);
  j.value("duration_s", round_to(r.duration_s, 3));
  j.value("registrations", r.counters.registrations);
  j.value("invalid_registrations", r.counters.invalid_registrations);
  j.value("frame_gaps", r.counters.gaps);
  j.value("fused_registrations", r.counters.fused);
  j.value("gated_registrations", r.counters.gated);
  j.value("imu_samples", r.counters.imu_samples);
  j.value("wheel_updates", r.counters.wheel_updates);
  j.value("malformed_frames", r.malformed_frames);
  metrics_json(j, "camera_only", r.camera_only);
  metrics_json(j, "fused", r.fused);
  // The same filter without the wheels (ToF + IMU, the method's own fusion) and without the ToF.
  metrics_json(j, "imu_camera", r.imu_camera);
  metrics_json(j, "imu_wheels", r.imu_wheels);
  j.value("fused_final_sigma_m", round_to(r.fused_final_sigma_m, 5));
  // Wall-clock figures (vary from run to run); everything above is deterministic.
  j.value("ms_per_frame", round_to(r.ms_per_frame_median, 3));
  j.value("ms_per_frame_mean", round_to(r.ms_per_frame_mean, 3));
  j.value("ms_per_frame_p95", round_to(r.ms_per_frame_p95, 3));
  j.end_object();
  std::string s = j.line();
  return s;
}

bool write_frames_csv(const std::string& path, const TofRunResult& r, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  std::fprintf(f, "t_s,valid,status,features,matches,pairs,inliers,rms_m,dx_m,dy_m,dyaw_deg,true_dx_m,true_dy_m,true_dyaw_deg,"
                  "true_x_m,true_y_m,true_yaw_deg,camera_x_m,camera_y_m,camera_yaw_deg,fused_x_m,fused_y_m,fused_yaw_deg\n");
  for (std::size_t i = 1; i < r.track.size(); ++i) {
    const TrackPoint& a = r.track[i - 1];
    const TrackPoint& p = r.track[i];
    // Ground truth's motion from the previous frame, in the previous base_link frame.
    const double c = std::cos(a.truth.yaw_rad), s = std::sin(a.truth.yaw_rad);
    const double gx = p.truth.x_m - a.truth.x_m, gy = p.truth.y_m - a.truth.y_m;
    std::fprintf(f, "%.4f,%d,%s,%d,%d,%d,%d,%.5f,%.5f,%.5f,%.4f,%.5f,%.5f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%.3f,%.4f,%.4f,%.3f\n",
                 static_cast<double>(p.t_ns) * 1e-9,
                 p.registration_valid ? 1 : 0,
                 p.has_previous ? vision::to_string(static_cast<vision::RegistrationStatus>(p.status)) : "no_previous", p.features,
                 p.matches, p.pairs, p.inliers, p.rms_m, p.dx_m, p.dy_m, p.dyaw_rad * 180 / M_PI, c * gx + s * gy, -s * gx + c * gy,
                 std::remainder(p.truth.yaw_rad - a.truth.yaw_rad, 2 * M_PI) * 180 / M_PI, p.truth.x_m, p.truth.y_m,
                 p.truth.yaw_rad * 180 / M_PI, p.camera.x_m, p.camera.y_m, p.camera.yaw_rad * 180 / M_PI, p.fused.x_m, p.fused.y_m,
                 p.fused.yaw_rad * 180 / M_PI);
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok && error) *error = "cannot write " + path;
  return ok;
}

bool write_tum(const std::string& path, const TofRunResult& r, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  std::fprintf(f, "# timestamp x y z qx qy qz qw (fused ToF + IMU + wheel odometry, odom frame)\n");
  for (const TrackPoint& p : r.track)
    std::fprintf(f, "%.9f %.6f %.6f 0 0 0 %.9f %.9f\n", static_cast<double>(p.t_ns) * 1e-9, p.fused.x_m, p.fused.y_m,
                 std::sin(p.fused.yaw_rad / 2), std::cos(p.fused.yaw_rad / 2));
  const bool ok = std::fclose(f) == 0;
  if (!ok && error) *error = "cannot write " + path;
  return ok;
}

}  // namespace robot::app
