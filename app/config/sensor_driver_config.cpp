#include "app/config/sensor_driver_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "app/config/config_map.hpp"

namespace robot::app {

namespace {

constexpr std::int64_t kMaxGuid = std::numeric_limits<std::int64_t>::max();

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& d : v) s += (s.empty() ? "" : ", ") + d;
  return s;
}

// What kind of device a driver is, for the message when it lands in a role it cannot serve.
const char* driver_kind(const std::string& d) {
  if (d == "aravis" || d == "v4l2" || d == "dc1394") return "a mono camera driver";
  if (d == "bumblebee2") return "a stereo head (two cameras in one stream)";
  if (d == "sr3000") return "a time-of-flight camera";
  return nullptr;
}

void read_aravis(ConfigMap m, const RoleGeometry& g, drivers::aravis::AravisParams& a) {
  a.camera = m.string("camera", a.camera);
  a.pixel_format = m.string("pixel_format", a.pixel_format, {"Mono8", "Mono16", "BayerRG8", "BayerGR8", "BayerGB8", "BayerBG8"});
  a.roi_x = static_cast<int>(m.integer("roi_x_px", a.roi_x, 0, 16384));
  a.roi_y = static_cast<int>(m.integer("roi_y_px", a.roi_y, 0, 16384));
  a.width = g.width;  // the role's image: its calibration is for this size
  a.height = g.height;
  a.frame_rate_hz = g.rate_hz;
  a.exposure_us = m.number("exposure_us", a.exposure_us, 0, 1e7);
  a.gain_db = m.number("gain_db", a.gain_db, -1, 100);
  a.packet_socket = m.boolean("packet_socket", a.packet_socket);
  a.stream_buffers = static_cast<int>(m.integer("stream_buffers", a.stream_buffers, 2, 64));
  a.pool_slots = static_cast<int>(m.integer("pool_slots", a.pool_slots, 2, 64));
  a.lost_after_s = m.number("lost_after_s", a.lost_after_s, 0.05, 60);
  a.reconnect_interval_s = m.number("reconnect_interval_s", a.reconnect_interval_s, 0.05, 60);
  if (a.pixel_format == "Mono16") m.fail("pixel_format", "Mono16: the camera roles' pipelines read 8-bit grey (Mono8 or a Bayer layout)");
  m.finish();
}

void read_v4l2(ConfigMap m, const RoleGeometry& g, drivers::v4l2::V4l2Params& v) {
  v.device = m.string("device", v.device);
  if (v.device.empty()) m.fail("device", "names no device (/dev/video0, or a /dev/v4l/by-id/ link)");
  v.pixel_format = m.string("pixel_format", v.pixel_format, {"YUYV", "GREY"});
  v.width = g.width;
  v.height = g.height;
  v.frame_rate_hz = g.rate_hz;
  v.buffers = static_cast<int>(m.integer("buffers", v.buffers, 2, 32));
  v.pool_slots = static_cast<int>(m.integer("pool_slots", v.pool_slots, 2, 64));
  v.lost_after_s = m.number("lost_after_s", v.lost_after_s, 0.05, 60);
  v.reopen_interval_s = m.number("reopen_interval_s", v.reopen_interval_s, 0.05, 60);
  m.finish();
}

// The camera-side keys shared by a mono IIDC camera and the Bumblebee2.
void read_iidc(ConfigMap& m, drivers::dc1394::Dc1394Params& p) {
  p.guid = static_cast<std::uint64_t>(m.integer("guid", static_cast<std::int64_t>(p.guid), 0, kMaxGuid));
  p.unit = static_cast<int>(m.integer("unit", p.unit, -1, 16));
  p.video.iso_speed_mbps = static_cast<int>(m.integer("iso_speed_mbps", p.video.iso_speed_mbps, 100, 3200));
  static const int kSpeeds[] = {100, 200, 400, 800, 1600, 3200};
  if (std::find(std::begin(kSpeeds), std::end(kSpeeds), p.video.iso_speed_mbps) == std::end(kSpeeds))
    m.fail("iso_speed_mbps", "must be 100, 200, 400, 800, 1600 or 3200");
  p.video.b_mode = m.boolean("b_mode", p.video.b_mode);
  if (p.video.iso_speed_mbps > 400 && !p.video.b_mode) m.fail("iso_speed_mbps", "above 400 Mb/s needs b_mode: true (1394B)");
  p.dma_buffers = static_cast<int>(m.integer("dma_buffers", p.dma_buffers, 2, 64));
  p.pool_slots = static_cast<int>(m.integer("pool_slots", p.pool_slots, 2, 64));
  p.exposure_us = m.number("exposure_us", p.exposure_us, 0, 1e7);
  p.lost_after_s = m.number("lost_after_s", p.lost_after_s, 0.05, 60);
  p.reconnect_interval_s = m.number("reconnect_interval_s", p.reconnect_interval_s, 0.05, 60);
}

void read_dc1394(ConfigMap m, const RoleGeometry& g, drivers::dc1394::Dc1394Params& p) {
  read_iidc(m, p);
  auto& v = p.video;
  const std::string mode = m.string("video_mode", "fixed", {"fixed", "format7_0", "format7_1", "format7_2", "format7_3",
                                                            "format7_4", "format7_5", "format7_6", "format7_7"});
  v.format7 = mode != "fixed";
  v.format7_mode = v.format7 ? mode.back() - '0' : 0;
  v.left = static_cast<int>(m.integer("roi_x_px", v.left, 0, 16384));
  v.top = static_cast<int>(m.integer("roi_y_px", v.top, 0, 16384));
  if (!v.format7 && (v.left || v.top)) m.fail("roi_x_px", "a region of interest needs a Format7 video_mode");
  m.string("coding", "mono8", {"mono8"});  // the camera roles' pipelines read 8-bit grey
  v.coding = drivers::dc1394::ColorCoding::Mono8;
  v.width = g.width;
  v.height = g.height;
  v.frame_rate_hz = g.rate_hz;
  m.finish();
}

void read_raw_camera(ConfigMap m, drivers::dc1394::RawCameraCalibration& c) {
  c.fx = m.required_number("fx_px", 1, 1e5);
  c.fy = m.required_number("fy_px", 1, 1e5);
  c.cx = m.required_number("cx_px", -1e4, 1e5);
  c.cy = m.required_number("cy_px", -1e4, 1e5);
  const auto d = m.numbers("distortion_k1_k2_p1_p2_k3", 5, {0, 0, 0, 0, 0}, -5, 5);
  std::copy(d.begin(), d.end(), c.distortion.begin());
  const auto r = m.numbers("rectify_rotation", 9, {1, 0, 0, 0, 1, 0, 0, 0, 1}, -1.000001, 1.000001);
  std::copy(r.begin(), r.end(), c.rectify_rotation.begin());
  // A rotation: orthonormal rows (a typo in one entry would warp the image silently otherwise).
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += r[static_cast<std::size_t>(3 * i + k)] * r[static_cast<std::size_t>(3 * j + k)];
      if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-3) m.fail("rectify_rotation", "is not a rotation (its rows must be orthonormal)");
    }
  m.finish();
}

void read_bumblebee2(ConfigMap m, const RoleGeometry& g, drivers::dc1394::Bumblebee2Params& b) {
  read_iidc(m, b.camera);
  auto& v = b.camera.video;
  v.format7 = true;
  v.format7_mode = static_cast<int>(m.integer("format7_mode", 3, 0, 7));
  v.coding = m.string("coding", "raw16", {"raw16", "mono16"}) == "raw16" ? drivers::dc1394::ColorCoding::Raw16
                                                                         : drivers::dc1394::ColorCoding::Mono16;
  v.width = static_cast<int>(m.integer("raw_width_px", 640, 16, 4096));
  v.height = static_cast<int>(m.integer("raw_height_px", 480, 16, 4096));
  v.frame_rate_hz = g.rate_hz;
  b.right_first = m.string("first_image", "right", {"right", "left"}) == "right";
  if (!m.has("left")) m.fail("left", "required: the left camera's calibration (fx_px, fy_px, cx_px, cy_px, distortion, rectify_rotation)");
  if (!m.has("right")) m.fail("right", "required: the right camera's calibration");
  read_raw_camera(m.map("left"), b.left);
  read_raw_camera(m.map("right"), b.right);
  b.rectified = {g.width, g.height, g.fx, g.fy, g.cx, g.cy};
  m.finish();
}

void read_sr3000(ConfigMap m, const RoleGeometry& g, drivers::sr3000::Sr3000Params& s) {
  s.library = m.string("library", s.library);
  if (s.library.empty()) m.fail("library", "names no library (libmesasr.so, or its path)");
  s.serial = static_cast<unsigned int>(m.integer("serial", s.serial, 0, 0xFFFFFFFFLL));
  s.integration_time_ms = m.number("integration_time_ms", s.integration_time_ms, 0.2, 51.2);
  s.auto_exposure = m.boolean("auto_exposure", s.auto_exposure);
  s.timeout_ms = static_cast<int>(m.integer("timeout_ms", s.timeout_ms, 10, 60000));
  s.amplitude_threshold = m.number("amplitude_threshold", s.amplitude_threshold, 0, 65535);
  s.failures_before_reset = static_cast<int>(m.integer("failures_before_reset", s.failures_before_reset, 1, 1000));
  s.reopen_interval_ms = static_cast<int>(m.integer("reopen_interval_ms", s.reopen_interval_ms, 10, 60000));
  s.modulation_hz = g.modulation_hz;  // checked against what the SR3000 can do by the caller
  s.fx = g.fx;
  s.fy = g.fy;
  s.cx = g.cx;
  s.cy = g.cy;
  m.finish();
}

}  // namespace

const char* role_key(SensorRole r) {
  switch (r) {
    case SensorRole::Mono: return "mono_camera";
    case SensorRole::Forward: return "forward_camera";
    case SensorRole::Stereo: return "stereo";
    case SensorRole::Tof: return "tof";
  }
  return "?";
}

const std::vector<std::string>& drivers_for(SensorRole r) {
  static const std::vector<std::string> kCamera{"sim", "aravis", "v4l2", "dc1394"};
  static const std::vector<std::string> kStereo{"sim", "bumblebee2"};
  static const std::vector<std::string> kTof{"sim", "sr3000"};
  return r == SensorRole::Stereo ? kStereo : r == SensorRole::Tof ? kTof : kCamera;
}

void read_sensor_driver(ConfigMap& m, SensorRole r, const RoleGeometry& g, SensorDriver& out) {
  const std::vector<std::string>& allowed = drivers_for(r);
  out.driver = m.string("driver", out.driver);
  if (std::find(allowed.begin(), allowed.end(), out.driver) == allowed.end()) {
    const char* kind = driver_kind(out.driver);
    m.fail("driver", "'" + printable(out.driver) + "' " +
                         (kind ? std::string("is ") + kind + " and cannot feed " + role_key(r) : std::string("is no driver robotd knows")) +
                         " (" + role_key(r) + " takes " + joined(allowed) + ")");
  }
  // Every driver's section is looked at, so that one for another driver (left over after a
  // change of `driver`) is an error rather than silently ignored.
  for (const std::string& d : allowed) {
    if (d == "sim" || !m.has(d)) continue;
    if (d != out.driver) m.fail(d, "is the section of driver " + d + ", but driver is " + out.driver);
  }
  if (out.driver == "aravis") read_aravis(m.map("aravis"), g, out.aravis);
  if (out.driver == "v4l2") read_v4l2(m.map("v4l2"), g, out.v4l2);
  if (out.driver == "dc1394") read_dc1394(m.map("dc1394"), g, out.dc1394);
  if (out.driver == "bumblebee2") read_bumblebee2(m.map("bumblebee2"), g, out.bumblebee2);
  if (out.driver == "sr3000") {
    static const double kHz[] = {40e6, 30e6, 21e6, 20e6, 19e6};
    if (std::none_of(std::begin(kHz), std::end(kHz), [&](double f) { return std::abs(f - g.modulation_hz) < 1; }))
      m.fail("modulation_hz", "the SR3000 modulates at 40, 30, 21, 20 or 19 MHz (4.0e7, 3.0e7, 2.1e7, 2.0e7, 1.9e7)");
    read_sr3000(m.map("sr3000"), g, out.sr3000);
  }
}

}  // namespace robot::app
