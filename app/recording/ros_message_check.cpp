// Decoding checks of the message types robotd records: every field read, with nothing left over but
// CDR's end padding (under 4 bytes), so a corrupt length or a cut message is told apart from a good one.
#include "app/recording/cdr.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/recording/safety_inputs_message.hpp"

namespace robot::recording {

namespace {
bool doubles(CdrReader& r, int n) {
  double v = 0;
  for (int i = 0; i < n; ++i)
    if (!r.get(v)) return false;
  return true;
}
bool header(CdrReader& r, std::int64_t* stamp_out = nullptr) {
  std::int64_t stamp = 0;
  std::string frame;
  if (!r.stamp(stamp) || !r.str(frame)) return false;
  if (stamp_out) *stamp_out = stamp;
  return true;
}
bool double_sequence(CdrReader& r, std::uint32_t max) {
  std::uint32_t n = 0;
  return r.get(n) && n <= max && doubles(r, static_cast<int>(n));
}
bool finished(const CdrReader& r) { return r.ok() && r.left() < 4; }

bool odometry(const std::uint8_t* d, std::size_t n, std::int64_t* stamp) {
  CdrReader r(d, n);
  std::string child;
  return header(r, stamp) && r.str(child) && doubles(r, 7 + 36 + 6 + 36) && finished(r);
}
bool joint_state(const std::uint8_t* d, std::size_t n, std::int64_t* stamp) {
  CdrReader r(d, n);
  std::uint32_t names = 0;
  std::string s;
  if (!header(r, stamp) || !r.get(names) || names > 4096) return false;
  for (std::uint32_t i = 0; i < names; ++i)
    if (!r.str(s)) return false;
  return double_sequence(r, 4096) && double_sequence(r, 4096) && double_sequence(r, 4096) && finished(r);
}
bool camera_info(const std::uint8_t* d, std::size_t n, std::int64_t* stamp) {
  CdrReader r(d, n);
  std::uint32_t u = 0;
  std::uint8_t rectify = 0;
  std::string model;
  if (!header(r, stamp) || !r.get(u) || !r.get(u) || !r.str(model) || !double_sequence(r, 64) || !doubles(r, 9 + 9 + 12)) return false;
  for (int i = 0; i < 2 + 4; ++i)
    if (!r.get(u)) return false;
  return r.get(rectify) && rectify <= 1 && finished(r);
}
bool point_cloud2(const std::uint8_t* d, std::size_t n, std::int64_t* stamp) {
  CdrReader r(d, n);
  std::uint32_t height = 0, width = 0, n_fields = 0, u = 0, point_step = 0, row_step = 0, len = 0;
  std::uint8_t b = 0, dense = 0;
  std::string name;
  if (!header(r, stamp) || !r.get(height) || !r.get(width) || !r.get(n_fields) || n_fields > 64) return false;
  for (std::uint32_t i = 0; i < n_fields; ++i)
    if (!r.str(name) || !r.get(u) || !r.get(b) || b < 1 || b > 8 || !r.get(u)) return false;
  if (!r.get(b) || b > 1 || !r.get(point_step) || !r.get(row_step)) return false;
  const std::uint8_t* data = r.bytes(len);
  return data != nullptr && static_cast<std::uint64_t>(row_step) * height == len &&
         static_cast<std::uint64_t>(point_step) * width <= row_step && r.get(dense) && dense <= 1 && finished(r);
}
bool occupancy_grid(const std::uint8_t* d, std::size_t n, std::int64_t* stamp) {
  CdrReader r(d, n);
  std::int64_t load_time = 0;
  float resolution = 0;
  std::uint32_t width = 0, height = 0, len = 0;
  if (!header(r, stamp) || !r.stamp(load_time) || !r.get(resolution) || !r.get(width) || !r.get(height) || !doubles(r, 7))
    return false;
  return r.bytes(len) != nullptr && len == static_cast<std::uint64_t>(width) * height && finished(r);
}
}  // namespace

bool decode_base_command(const std::uint8_t* data, std::size_t n, hal::BaseCommand& c) {
  CdrReader r(data, n);
  std::string frame;
  std::uint8_t enable = 0;
  if (!r.stamp(c.timestamp_ns) || !r.str(frame) || !r.get(c.wheel_rate_radps[0]) || !r.get(c.wheel_rate_radps[1]) || !r.get(enable))
    return false;
  c.enable = enable != 0;
  return enable <= 1 && finished(r);
}

MessageCheck check_message(const std::string& schema, const std::string& encoding, const std::uint8_t* d, std::size_t n,
                           std::int64_t* stamp) {
  if (encoding != "cdr") return MessageCheck::Unknown;
  auto result = [](bool ok) { return ok ? MessageCheck::Decoded : MessageCheck::Undecodable; };
  std::int64_t t = 0;
  if (schema == kImageSchema.name) {
    std::uint32_t w = 0, h = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    const bool ok = decode_image(d, n, t, w, h, enc, step, px) && static_cast<std::uint64_t>(w) <= step &&
                    static_cast<std::size_t>(px - d) + static_cast<std::size_t>(step) * h + 4 > n;
    if (ok && stamp) *stamp = t;
    return result(ok);
  }
  if (schema == kImuSchema.name) {
    CdrReader r(d, n);
    return result(header(r, stamp) && doubles(r, 4 + 9 + 3 + 9 + 3 + 9) && finished(r));
  }
  if (schema == kOdometrySchema.name) return result(odometry(d, n, stamp));
  if (schema == kPoseStampedSchema.name) {
    CdrReader r(d, n);
    return result(header(r, stamp) && doubles(r, 7) && finished(r));
  }
  if (schema == kJointStateSchema.name) return result(joint_state(d, n, stamp));
  if (schema == kBaseCommandSchema.name) {
    hal::BaseCommand c;
    const bool ok = decode_base_command(d, n, c);
    if (ok && stamp) *stamp = c.timestamp_ns;
    return result(ok);
  }
  if (schema == kCameraInfoSchema.name) return result(camera_info(d, n, stamp));
  if (schema == kPointCloud2Schema.name) return result(point_cloud2(d, n, stamp));
  if (schema == kOccupancyGridSchema.name) return result(occupancy_grid(d, n, stamp));
  if (schema == kRunInfoSchema.name) {
    RunInfo info;
    const bool ok = decode_run_info(d, n, t, info);
    if (ok && stamp) *stamp = t;
    return result(ok);
  }
  if (schema == kSafetyInputsSchema.name) {
    SafetyInputsReading reading;
    const bool ok = decode_safety_inputs(d, n, reading);
    if (ok && stamp) *stamp = reading.stamp_ns;
    return result(ok);
  }
  return MessageCheck::Unknown;
}

}  // namespace robot::recording
