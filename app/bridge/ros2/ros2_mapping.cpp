#include "app/bridge/ros2/ros2_mapping.hpp"

#include <arpa/inet.h>

#include <array>

namespace robot::bridge::ros2 {

std::string dds_topic_name(const std::string& ros_topic) {
  if (ros_topic.size() < 2 || ros_topic[0] != '/') return {};
  return "rt" + ros_topic;
}

std::string dds_type_name(const std::string& ros2msg_name) {
  const std::size_t a = ros2msg_name.find('/');
  if (a == std::string::npos || a == 0) return {};
  const std::size_t b = ros2msg_name.find('/', a + 1);
  if (b == std::string::npos || ros2msg_name.compare(a + 1, b - a - 1, "msg") != 0) return {};
  const std::string type = ros2msg_name.substr(b + 1);
  if (type.empty() || type.find('/') != std::string::npos) return {};
  return ros2msg_name.substr(0, a) + "::msg::dds_::" + type + "_";
}

QosProfile qos_for_schema(const std::string& ros2msg_name) {
  static const std::array<const char*, 7> kSensor = {"sensor_msgs/msg/Image",       "sensor_msgs/msg/CompressedImage",
                                                     "sensor_msgs/msg/Imu",         "sensor_msgs/msg/CameraInfo",
                                                     "sensor_msgs/msg/LaserScan",   "sensor_msgs/msg/PointCloud2",
                                                     "sensor_msgs/msg/MagneticField"};
  for (const char* s : kSensor)
    if (ros2msg_name == s) return {false, 5, "sensor_data"};
  return {true, 10, "default"};
}

QosProfile cmd_vel_qos() { return {false, 10, "best_effort"}; }

bool is_loopback_interface(const std::string& interface) {
  if (interface == "lo") return true;
  in_addr a{};
  return inet_pton(AF_INET, interface.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

std::string cyclone_config_xml(const app::Ros2Settings& s) {
  if (s.interface.empty()) return {};
  in_addr a{};
  const bool address = inet_pton(AF_INET, s.interface.c_str(), &a) == 1;
  std::string x = "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface ";
  x += (address ? "address=\"" : "name=\"") + s.interface + "\"/></Interfaces>";
  const bool lo = is_loopback_interface(s.interface);
  if (lo) x += "<AllowMulticast>false</AllowMulticast>";
  x += "</General>";
  // Without multicast, a participant finds the others by sending to the unicast discovery ports of
  // participant indices 0..MaxAutoParticipantIndex on the peer: each process takes a free index.
  if (lo)
    x += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
         "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery>";
  x += "</Domain></CycloneDDS>";
  return x;
}

}  // namespace robot::bridge::ros2
