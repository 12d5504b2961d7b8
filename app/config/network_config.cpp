#include "app/config/network_config.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <cstdlib>

#include "app/config/config_map.hpp"

namespace robot::app {

namespace {
bool is_ipv4(const std::string& a) {
  in_addr addr{};
  return inet_pton(AF_INET, a.c_str(), &addr) == 1;
}

[[noreturn]] void flag_error(const std::string& flag, const std::string& what) {
  throw ConfigError("command line", 0, 0, flag, what);
}

int parse_int(const std::string& flag, const std::string& s, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
    flag_error(flag, "'" + s + "' is not a number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return static_cast<int>(v);
}
}  // namespace

NetworkConfig read_network_config(ConfigMap m, const NetworkConfig& def) {
  NetworkConfig n = def;
  {
    ConfigMap f = m.map("foxglove");
    auto& s = n.foxglove;
    s.enabled = f.boolean("enabled", s.enabled);
    s.address = f.string("address", s.address);
    if (!is_ipv4(s.address)) f.fail("address", "'" + s.address + "' is not an IPv4 address (127.0.0.1 for loopback)");
    s.port = static_cast<int>(f.integer("port", s.port, 0, 65535));
    s.teleop = f.boolean("teleop", s.teleop);
    s.image_rate_hz = f.number("image_rate_hz", s.image_rate_hz, 0.1, 1000);
    s.queue_mb = f.number("queue_mb", s.queue_mb, 1, 1024);
    f.finish();
  }
  {
    ConfigMap r = m.map("ros2");
    auto& s = n.ros2;
    s.enabled = r.boolean("enabled", s.enabled);
    // ROS 2 maps a domain to UDP ports 7400 + 250 * domain: 232 is the last that fits.
    s.domain_id = static_cast<int>(r.integer("domain_id", s.domain_id, 0, 232));
    s.interface = r.string("interface", s.interface);
    // An interface name or an IPv4 address (it goes into Cyclone DDS's XML configuration).
    bool ok = s.interface.size() <= 64;
    for (char ch : s.interface) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_' || ch == ':');
    if (!ok) r.fail("interface", "'" + s.interface + "' is not an interface name or an IPv4 address");
    s.topics = r.string_list("topics", s.topics, 64);
    for (const std::string& t : s.topics)
      if (t.empty() || t[0] != '/') r.fail("topics", "'" + t + "' is not a topic name (they start with /)");
    s.cmd_vel = r.boolean("cmd_vel", s.cmd_vel);
    s.queue_mb = r.number("queue_mb", s.queue_mb, 1, 1024);
    r.finish();
  }
  m.finish();
  return n;
}

void apply_foxglove_flag(NetworkConfig& net, const std::string& value) {
  const std::size_t colon = value.rfind(':');
  std::string address = net.foxglove.address, port = value;
  if (colon != std::string::npos) {
    address = value.substr(0, colon);
    port = value.substr(colon + 1);
    if (!is_ipv4(address)) flag_error("--foxglove", "'" + address + "' is not an IPv4 address");
  }
  net.foxglove.port = parse_int("--foxglove", port, 0, 65535);  // 0: any free port (printed at start-up)
  net.foxglove.address = address;
  net.foxglove.enabled = true;
}

void apply_ros2_flag(NetworkConfig& net, const std::string& value) {
  if (!value.empty()) net.ros2.domain_id = parse_int("--ros2", value, 0, 232);
  net.ros2.enabled = true;
}

}  // namespace robot::app
