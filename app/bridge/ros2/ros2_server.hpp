#pragma once
// robotd on a ROS 2 system, over Cyclone DDS (the DDS of ROS 2's default middleware): the robot
// file's topics (network.ros2.topics) as ROS 2 names and types them (ros2_mapping.hpp), written as
// the CDR the recorder already encoded (raw_cdr_type.hpp), and — with network.ros2.cmd_vel — a
// geometry_msgs/Twist subscription on cmd_vel handed to the teleoperation sink (steering timeout,
// safety supervisor). One thread of its own, not real-time: it drains the server's ring on the
// publication layer, so a stalled DDS costs the loops nothing (the ring refuses and counts).
#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/bridge/live_server.hpp"
#include "app/bridge/ros2/ros2_mapping.hpp"

namespace robot::bridge::ros2 {

class Ros2Server final : public LiveServer {
 public:
  // Start-up: adds the server's consumer to the bus (ros2.queue_mb). teleop is used only with
  // settings.cmd_vel.
  Ros2Server(const app::Ros2Settings& settings, LiveBus& bus, TeleopSink* teleop);
  ~Ros2Server() override;

  const char* name() const override { return "ros2"; }
  std::string start() override;
  void stop() noexcept override;
  void write_report(app::JsonWriter& j) const override;
  std::string endpoint() const override;  // "ROS 2 domain 42 (interface 127.0.0.1): rt/odom rt/imu"

 private:
  struct Topic {
    std::string ros_topic;
    std::string dds_topic;
    std::string dds_type;
    std::string schema;
    std::string problem;  // why it is not published ("" while it is)
    QosProfile qos;
    int channel = -1;
    dds_entity_t writer = 0;
    const struct ddsi_sertype* sertype = nullptr;
    std::atomic<std::uint64_t> sent{0}, write_errors{0}, malformed{0};
    std::int64_t first_ns = 0, last_ns = 0;  // server thread: when the first / last message went out
    std::uint32_t matched_total = 0;         // readers ever matched, read at stop()
  };

  void run() noexcept;
  std::string bind_channels();  // writers for configured topics the recorder has declared
  void publish(const struct RingMessage& m) noexcept;
  void take_cmd_vel() noexcept;
  std::string create_cmd_vel_reader();

  app::Ros2Settings settings_;
  LiveBus& bus_;
  LiveConsumer& consumer_;
  TeleopSink* teleop_;
  std::vector<std::unique_ptr<Topic>> topics_;  // one per configured topic
  std::vector<Topic*> by_channel_;              // bus channel id -> its topic (server thread)
  std::uint64_t seen_version_ = ~std::uint64_t{0};

  dds_entity_t domain_ = 0;  // only when the robot file names an interface
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t cmd_reader_ = 0;
  dds_entity_t waitset_ = 0;
  std::string config_source_;
  std::atomic<std::uint64_t> cmd_received_{0}, cmd_applied_{0}, cmd_malformed_{0}, cmd_refused_{0};
  std::uint32_t cmd_matched_total_ = 0;

  std::atomic<bool> stopping_{false};
  std::thread thread_;
  bool started_ = false;
};

}  // namespace robot::bridge::ros2
