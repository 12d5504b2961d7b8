#include "app/replay/replay_recording.hpp"

#include <algorithm>

namespace robot::app {

namespace rec = robot::recording;

Eigen::Isometry3d isometry_of(const rec::Pose3& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  T.linear() = Eigen::Quaterniond(p.orientation_xyzw[3], p.orientation_xyzw[0], p.orientation_xyzw[1], p.orientation_xyzw[2])
                   .normalized()
                   .toRotationMatrix();
  return T;
}

namespace {
// Pairs the images of a and b (each in time order) that carry the same stamp; a half pair (a
// cut-off file, a dropped message) is left out.
template <typename Pair>
void pair_by_stamp(const std::vector<RecordedImage>& a, const std::vector<RecordedImage>& b, std::vector<Pair>& out) {
  std::size_t j = 0;
  for (const RecordedImage& x : a) {
    while (j < b.size() && b[j].timestamp_ns < x.timestamp_ns) ++j;
    if (j < b.size() && b[j].timestamp_ns == x.timestamp_ns) out.push_back({x, b[j++]});
  }
}
}  // namespace

std::string ReplayRecording::open(const std::string& path) {
  std::string err = load_replay_log(path, log_);
  if (!err.empty()) return err;
  err = reader_.open(path);
  if (!err.empty()) return err;
  std::vector<RecordedImage> depth, amplitude, left, right;
  err = reader_.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    topics_.insert(topic);
    end_ns_ = std::max(end_ns_, static_cast<std::int64_t>(m.log_time_ns));
    // The clock starts with the data: what robotd writes once at its start (what it ran, the
    // calibration) may carry another time base in a recording that was edited or merged.
    if (topic != "/robotd/run_info" && topic.rfind("/calibration/", 0) != 0)
      start_ns_ = std::min(start_ns_, static_cast<std::int64_t>(m.log_time_ns));
    std::int64_t stamp = 0;
    if (topic == "/tof/depth" || topic == "/tof/amplitude") {
      std::uint32_t w = 0, h = 0;
      std::string enc;
      if (!rec::decode_image_header(m.data, m.size, stamp, w, h, enc)) {
        ++log_.malformed;
        return true;
      }
      (topic == "/tof/depth" ? depth : amplitude).push_back({stamp, m.data, m.size});
    } else if (topic == "/camera/mono/image" || topic == "/camera/forward/image" || topic == "/stereo/left/image" ||
               topic == "/stereo/right/image") {
      std::uint32_t w = 0, h = 0;
      std::string enc;
      if (!rec::decode_image_header(m.data, m.size, stamp, w, h, enc) || enc != "mono8") {
        ++log_.malformed;
        return true;
      }
      auto& list = topic == "/camera/mono/image" ? mono_ : topic == "/camera/forward/image" ? forward_ : topic == "/stereo/left/image" ? left : right;
      list.push_back({stamp, m.data, m.size});
    } else if (topic == "/camera/mono/camera_info") {
      if (rec::decode_camera_info(m.data, m.size, stamp, mono_cal_.info)) mono_cal_.have = true;
      else ++log_.malformed;
    } else if (topic == "/tof/camera_info") {
      if (rec::decode_camera_info(m.data, m.size, stamp, tof_cal_.info)) tof_cal_.have = true;
      else ++log_.malformed;
    } else if (topic == "/calibration/tof_optical" || topic == "/calibration/imu_link" || topic == "/calibration/mono_optical") {
      rec::Pose3 p;
      if (!rec::decode_pose_stamped(m.data, m.size, stamp, p)) {
        ++log_.malformed;
        return true;
      }
      if (topic == "/calibration/imu_link") {
        base_to_imu_ = isometry_of(p);
        have_imu_mount_ = true;
      } else if (topic == "/calibration/mono_optical") {
        mono_cal_.base_to_optical = isometry_of(p);
      } else {
        tof_cal_.base_to_optical = isometry_of(p);
      }
    } else if (topic == "/robotd/run_info") {
      if (rec::decode_run_info(m.data, m.size, stamp, run_info_)) have_run_info_ = true;
      else ++log_.malformed;
    }
    return true;
  });
  if (!err.empty()) return err;
  // A ToF frame is its depth and amplitude images of the same stamp; a half pair (cut-off file) is dropped.
  auto by_time = [](const RecordedImage& a, const RecordedImage& b) { return a.timestamp_ns < b.timestamp_ns; };
  std::stable_sort(depth.begin(), depth.end(), by_time);
  std::stable_sort(amplitude.begin(), amplitude.end(), by_time);
  std::stable_sort(mono_.begin(), mono_.end(), by_time);
  std::stable_sort(forward_.begin(), forward_.end(), by_time);
  std::stable_sort(left.begin(), left.end(), by_time);
  std::stable_sort(right.begin(), right.end(), by_time);
  pair_by_stamp(depth, amplitude, tof_);
  // Likewise a stereo frame is its left and right images of one exposure.
  pair_by_stamp(left, right, stereo_);
  return {};
}

}  // namespace robot::app
