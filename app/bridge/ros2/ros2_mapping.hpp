#pragma once
// How robotd's channels appear to ROS 2 (the naming rmw_cyclonedds uses, so that `ros2 topic echo
// /odom` on the same domain finds them): topic `/odom` is the DDS topic `rt/odom`, the ros2msg
// schema `nav_msgs/msg/Odometry` the DDS type `nav_msgs::msg::dds_::Odometry_`, and the QoS is
// ROS 2's: the sensor-data profile for camera and IMU streams, the default profile for the rest.
// Also the Cyclone DDS configuration for the robot file's interface. No DDS calls: unit-tested alone.
#include <string>

#include "app/config/network_config.hpp"

namespace robot::bridge::ros2 {

// "/odom" -> "rt/odom"; "" for a name that is not an absolute ROS topic.
std::string dds_topic_name(const std::string& ros_topic);

// "nav_msgs/msg/Odometry" -> "nav_msgs::msg::dds_::Odometry_"; "" unless the name is pkg/msg/Type.
std::string dds_type_name(const std::string& ros2msg_name);

struct QosProfile {
  bool reliable = true;
  int depth = 10;       // KEEP_LAST depth
  const char* name = "default";
};
// rmw_qos_profile_sensor_data (best effort, keep last 5) for images, IMU, camera info, scans and
// point clouds; rmw_qos_profile_default (reliable, keep last 10) otherwise (odometry, joint states,
// poses: state a late or lossy subscriber should still get whole).
QosProfile qos_for_schema(const std::string& ros2msg_name);
// cmd_vel: best effort keep last 10 (a best-effort reader matches reliable and best-effort
// publishers alike; a command is worth only its newest value, and robotd applies the newest).
QosProfile cmd_vel_qos();

// The Cyclone DDS configuration (XML) for settings.interface, or "" to leave Cyclone's own
// (CYCLONEDDS_URI, as ROS 2 does). On a loopback interface (127.x or "lo") discovery goes by
// unicast to 127.0.0.1: loopback has no multicast on Linux.
std::string cyclone_config_xml(const app::Ros2Settings& settings);
bool is_loopback_interface(const std::string& interface);

}  // namespace robot::bridge::ros2
