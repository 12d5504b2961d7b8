#include "app/config/driver_config.hpp"

#include "app/config/config_map.hpp"

#include <iterator>
#include <utility>

namespace robot::app {

namespace {
void read_canopen(ConfigMap m, DriverSettings& d) {
  auto& w = d.wheels;
  d.can_interface = m.string("interface", d.can_interface);
  if (d.can_interface.empty() || d.can_interface == "unix:") m.fail("interface", "names no CAN interface (can0, or unix:PATH for robot hil-twins)");
  // The bus's bit rate. robotd does not set it: the interface is up before robotd starts
  // (robotd-can.service, or the systemd-networkd file made from this key, see README "Deploying
  // on a robot"). Checked here all the same, so that a bad value is an error naming the line.
  (void)m.integer("bitrate_bps", 500000, 10000, 1000000);
  w.left_node = static_cast<std::uint8_t>(m.integer("left_node", w.left_node, 1, 127));
  w.right_node = static_cast<std::uint8_t>(m.integer("right_node", w.right_node, 1, 127));
  if (w.left_node == w.right_node) m.fail("right_node", "must differ from left_node");
  // The drives' identity (their 0x1018 sub 1 and 2), checked at every set-up: robotd refuses
  // (exit 1) a node that answers with another. The defaults are hal_sim's drive twins'.
  w.vendor_id = static_cast<std::uint32_t>(m.integer("vendor_id", w.vendor_id, 0, 0xFFFFFFFFLL));
  w.product_code = static_cast<std::uint32_t>(m.integer("product_code", w.product_code, 0, 0xFFFFFFFFLL));
  w.counts_per_motor_rev =
      static_cast<double>(m.integer("counts_per_motor_rev", static_cast<std::int64_t>(w.counts_per_motor_rev), 1, 1000000000));
  w.gear_ratio = m.number("gear_ratio", w.gear_ratio, 0.01, 1e4);
  w.left_sign = m.integer("left_sign", w.left_sign, -1, 1) < 0 ? -1 : 1;
  w.right_sign = m.integer("right_sign", w.right_sign, -1, 1) < 0 ? -1 : 1;
  w.heartbeat_timeout_s = m.number("heartbeat_timeout_s", w.heartbeat_timeout_s, 0.05, 10);
  w.tpdo_missed_limit = static_cast<int>(m.integer("tpdo_missed_limit", w.tpdo_missed_limit, 1, 1000));
  // The drives' own supervision of robotd (written to them at start-up): what stops the wheels
  // when robotd dies.
  w.master_node = static_cast<std::uint8_t>(m.integer("master_node", w.master_node, 1, 127));
  if (w.master_node == w.left_node || w.master_node == w.right_node) m.fail("master_node", "must differ from the drives' node IDs");
  w.master_heartbeat_period_s = m.number("master_heartbeat_period_s", w.master_heartbeat_period_s, 0.01, 1);
  w.master_heartbeat_timeout_s = m.number("master_heartbeat_timeout_s", w.master_heartbeat_timeout_s, 0.02, 5);
  if (w.master_heartbeat_timeout_s < 2 * w.master_heartbeat_period_s)
    m.fail("master_heartbeat_timeout_s", "must be at least twice master_heartbeat_period_s (the drives must hear two heartbeats)");
  w.rpdo_timeout_s = m.number("rpdo_timeout_s", w.rpdo_timeout_s, 0.01, 5);
  w.quick_stop_decel_radps2 = m.number("quick_stop_decel_radps2", w.quick_stop_decel_radps2, 1, 1000);
  w.profile_accel_radps2 = m.number("profile_accel_radps2", w.profile_accel_radps2, 1, 1000);
  m.finish();
}

void read_imu(ConfigMap m, DriverSettings& d) {
  d.imu_driver = m.string("driver", d.imu_driver, {"none", "xsens"});
  auto& x = d.mti;
  x.port = m.string("port", x.port);
  x.baud = static_cast<int>(m.integer("baud", x.baud, 9600, 921600));
  static const int kBauds[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};
  bool standard = false;
  for (int b : kBauds) standard = standard || b == x.baud;
  if (!standard) m.fail("baud", "must be one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600");
  x.rate_hz = static_cast<int>(m.integer("rate_hz", x.rate_hz, 1, 400));
  const std::string proto = m.string("protocol", "mtdata2", {"mtdata2", "legacy_mtdata"});
  const bool legacy = proto == "legacy_mtdata";
  x.protocol = legacy ? drivers::xsens::MtiParams::Protocol::LegacyMtData : drivers::xsens::MtiParams::Protocol::MtData2;
  // The frame and number format the device is asked to output; samples come out in REP-103
  // either way. The 2008 MTi knows NWU (its default) and NED, and no float64.
  const std::string frame = m.string("coordinates", legacy ? "nwu" : "enu", {"enu", "ned", "nwu"});
  x.coordinates = frame == "ned" ? drivers::xsens::CoordinateSystem::Ned
                  : frame == "nwu" ? drivers::xsens::CoordinateSystem::Nwu : drivers::xsens::CoordinateSystem::Enu;
  const std::string format = m.string("number_format", "float32", {"float32", "fp1220", "fp1632", "float64"});
  x.number_format = format == "fp1220" ? drivers::xsens::NumberFormat::Fp1220
                    : format == "fp1632" ? drivers::xsens::NumberFormat::Fp1632
                    : format == "float64" ? drivers::xsens::NumberFormat::Float64 : drivers::xsens::NumberFormat::Float32;
  x.orientation_rate_hz = static_cast<int>(m.integer("orientation_rate_hz", 0, 0, 400));
  if (legacy) {
    if (frame == "enu") m.fail("coordinates", "legacy_mtdata devices output nwu or ned");
    if (format == "float64") m.fail("number_format", "legacy_mtdata devices have float32, fp1220 and fp1632");
    if (x.orientation_rate_hz != 0 && x.orientation_rate_hz != x.rate_hz)
      m.fail("orientation_rate_hz", "legacy_mtdata sends everything at rate_hz");
  } else {
    // An MTi 100-series outputs at divisors of 400 Hz and lowers any other rate.
    if (!drivers::xsens::mtdata2_rate_supported(x.rate_hz))
      m.fail("rate_hz", "mtdata2 devices output at divisors of 400 Hz (1, 2, 4, 5, 8, 10, 16, 20, 25, 40, 50, 80, 100, 200, 400)");
    const int orientation = x.orientation_rate_hz ? x.orientation_rate_hz : x.rate_hz;
    if (!drivers::xsens::mtdata2_rate_supported(orientation) || orientation > x.rate_hz)
      m.fail("orientation_rate_hz", "must be a divisor of 400 Hz and at most rate_hz (0: rate_hz)");
  }
  x.data_timeout_s = m.number("data_timeout_s", x.data_timeout_s, 0.01, 10);
  if (x.rate_hz * x.data_timeout_s < 2)
    m.fail("data_timeout_s", "must span at least two samples at rate_hz, or every gap between samples is a timeout");
  x.reply_timeout_s = m.number("reply_timeout_s", x.reply_timeout_s, 0.01, 10);
  m.finish();
}

void read_safety_io(ConfigMap m, DriverSettings& d) {
  d.safety_driver = m.string("driver", d.safety_driver, {"sim", "gpio"});
  auto& s = d.safety_io;
  d.gpio_chip = m.string("chip", d.gpio_chip);
  s.estop_line = m.string("estop_line", s.estop_line);
  s.estop_pressed_level = m.string("estop_pressed_level", s.estop_pressed_level ? "high" : "low", {"low", "high"}) == "high";
  s.motor_enable_line = m.string("motor_enable_line", s.motor_enable_line);
  s.enable_line = m.string("enable_line", s.enable_line);
  s.reset_line = m.string("reset_line", s.reset_line);
  s.led_line = m.string("led_line", s.led_line);
  s.debounce_ms = m.number("debounce_ms", s.debounce_ms, 0, 1000);
  // One line, one role: an e-stop that is also the motor-enable output, say, would never work.
  const std::pair<const char*, const std::string*> lines[] = {{"estop_line", &s.estop_line}, {"motor_enable_line", &s.motor_enable_line},
                                                              {"enable_line", &s.enable_line}, {"reset_line", &s.reset_line},
                                                              {"led_line", &s.led_line}};
  if (s.estop_line.empty()) m.fail("estop_line", "is empty: the e-stop needs its line");
  if (s.motor_enable_line.empty()) m.fail("motor_enable_line", "is empty: the motor enable needs its line");
  for (std::size_t i = 0; i < std::size(lines); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!lines[i].second->empty() && *lines[i].second == *lines[j].second)
        m.fail(lines[i].first, "'" + *lines[i].second + "' is already " + lines[j].first + ": each safety line has one role");
  m.finish();
}
}  // namespace

void read_driver_sections(ConfigMap& root, const std::string& base_driver, DriverSettings& out) {
  if (base_driver == "cia402" || root.has("canopen")) read_canopen(root.map("canopen"), out);
  read_imu(root.map("imu"), out);
  read_safety_io(root.map("safety_io"), out);
  ConfigMap hil = root.map("hil");
  out.hil = hil.boolean("enabled", out.hil);
  hil.finish();
}

}  // namespace robot::app
