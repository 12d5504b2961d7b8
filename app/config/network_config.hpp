#pragma once
// The robot on the network (robot file `network:`): the live Foxglove view and the ROS 2 link.
// Both are off by default; a teleoperation command from either is off unless asked for, and then
// goes through the steering timeout and the safety supervisor like a pipeline's command.
#include <string>
#include <vector>

namespace robot::app {

class ConfigMap;

struct FoxgloveSettings {
  bool enabled = false;
  std::string address = "127.0.0.1";  // loopback unless the robot file says otherwise
  int port = 8765;
  bool teleop = false;           // accept a client's /cmd_vel (geometry_msgs/Twist)
  double image_rate_hz = 10;     // per subscriber: camera channels are thinned to this rate
  double queue_mb = 64;          // the server's share of the publication layer
};

struct Ros2Settings {
  bool enabled = false;
  int domain_id = 0;
  std::string interface;         // network interface or address for DDS (empty: Cyclone's default)
  std::vector<std::string> topics = {"/odom", "/imu", "/wheels/joint_states", "/tof_odometry/odom"};
  bool cmd_vel = false;          // subscribe to cmd_vel (geometry_msgs/Twist)
  double queue_mb = 32;
};

struct NetworkConfig {
  FoxgloveSettings foxglove;
  Ros2Settings ros2;
  bool any() const { return foxglove.enabled || ros2.enabled; }
  bool teleop() const { return (foxglove.enabled && foxglove.teleop) || (ros2.enabled && ros2.cmd_vel); }
};

// Reads `network:` (an absent section keeps the defaults).
NetworkConfig read_network_config(ConfigMap network, const NetworkConfig& def = {});

// `robotd --foxglove [ADDR:]PORT`: sets enabled/address/port or throws ConfigError naming the flag.
void apply_foxglove_flag(NetworkConfig& net, const std::string& value);
// `robotd --ros2 [DOMAIN]` (empty value: the file's domain or 0).
void apply_ros2_flag(NetworkConfig& net, const std::string& value);

}  // namespace robot::app
