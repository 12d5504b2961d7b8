#include "app/tof/tof_recording.hpp"

#include <algorithm>
#include <cmath>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/replay/replay_recording.hpp"

namespace robot::app {

namespace rec = robot::recording;


std::string load_tof_recording(const std::string& path, TofRecording& out) {
  out = TofRecording{};
  out.path = path;
  // The wheels, IMU and ground truth decode exactly as for replay.
  ReplayLog log;
  std::string err = load_replay_log(path, log);
  if (!err.empty()) return err;
  out.imu = std::move(log.imu);
  out.wheels = std::move(log.wheels);
  out.truth = std::move(log.truth);
  out.truncated = log.truncated;
  out.malformed = log.malformed;
  rec::McapReader reader;
  err = reader.open(path);
  if (!err.empty()) return err;
  err = reader.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    std::int64_t stamp = 0;
    if (topic == "/tof/camera_info") {
      rec::CameraInfo ci;
      if (!rec::decode_camera_info(m.data, m.size, stamp, ci)) {
        ++out.malformed;
        return true;
      }
      out.intrinsics = {static_cast<int>(ci.width), static_cast<int>(ci.height), ci.fx, ci.fy, ci.cx, ci.cy};
      out.have_intrinsics = true;
    } else if (topic == "/calibration/tof_optical" || topic == "/calibration/imu_link") {
      rec::Pose3 p;
      if (!rec::decode_pose_stamped(m.data, m.size, stamp, p)) {
        ++out.malformed;
        return true;
      }
      if (topic == "/calibration/tof_optical") {
        out.base_to_tof = isometry_of(p);
        out.have_tof_mount = true;
      } else {
        out.base_to_imu = isometry_of(p);
      }
    } else if (topic == "/tof/depth") {
      ++out.depth_frames;
    } else if (topic == "/tof/amplitude") {
      ++out.amplitude_frames;
    }
    return true;
  });
  if (!err.empty()) return err;
  if (out.depth_frames == 0) return path + ": no ToF frames (/tof/depth) in this recording";
  if (!out.have_intrinsics) return path + ": no ToF intrinsics (/tof/camera_info) in this recording";
  if (!out.have_tof_mount) return path + ": no ToF mount (/calibration/tof_optical) in this recording";
  if (out.truth.empty()) return path + ": no ground truth (/ground_truth/odom) to measure against";
  return {};
}

bool truth_at(const std::vector<TruthPose>& truth, std::int64_t t, TruthPose& out) {
  if (truth.empty() || t < truth.front().timestamp_ns || t > truth.back().timestamp_ns) return false;
  auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const TruthPose& p, std::int64_t v) { return p.timestamp_ns < v; });
  if (it == truth.begin() || it->timestamp_ns == t) {
    out = *it;
    return true;
  }
  const TruthPose& b = *it;
  const TruthPose& a = *(it - 1);
  const double f = static_cast<double>(t - a.timestamp_ns) / static_cast<double>(b.timestamp_ns - a.timestamp_ns);
  out.timestamp_ns = t;
  out.x_m = a.x_m + f * (b.x_m - a.x_m);
  out.y_m = a.y_m + f * (b.y_m - a.y_m);
  out.yaw_rad = std::remainder(a.yaw_rad + f * std::remainder(b.yaw_rad - a.yaw_rad, 2 * M_PI), 2 * M_PI);
  return true;
}

}  // namespace robot::app
