#pragma once
// A network server fed by the publication layer (Foxglove WebSocket, ROS 2 over DDS). It runs on
// threads of its own, never real-time ones; start() after the recorder declared its channels,
// stop() before the bus goes away. A teleoperation command it receives goes to a TeleopSink,
// which robotd puts behind the steering timeout and the safety supervisor.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/bridge/live_bus.hpp"
#include "app/config/network_config.hpp"
#include "app/report/json_writer.hpp"

namespace robot::bridge {

class TeleopSink {
 public:
  virtual ~TeleopSink() = default;
  // Any non-real-time thread; the command is stamped on arrival. `source` tells operators apart
  // (a Foxglove client, the DDS link): the first one steers until it falls silent, and the
  // others are refused meanwhile. Returns whether the command was taken.
  virtual bool command(double linear_mps, double angular_radps, std::uint64_t source = 0) noexcept = 0;
};

class LiveServer {
 public:
  virtual ~LiveServer() = default;
  virtual const char* name() const = 0;  // the report key: "foxglove", "ros2"
  virtual std::string start() = 0;       // empty, or why it cannot serve (port taken, DDS down)
  virtual void stop() noexcept = 0;      // idempotent; joins the server's threads
  // Its counters, as members of an object the caller opened (clients, sent, dropped, ...).
  virtual void write_report(app::JsonWriter& j) const = 0;
  // Where a user connects, once started ("ws://127.0.0.1:8765"), for robotd's start-up line.
  virtual std::string endpoint() const { return {}; }
};

struct LiveServerContext {
  const app::NetworkConfig& network;
  LiveBus& bus;
  TeleopSink* teleop;  // null unless the robot file enables teleoperation
};

// The servers the network section enables, each with its consumer on the bus. Throws
// app::ConfigError for a server this build does not have.
std::vector<std::unique_ptr<LiveServer>> make_live_servers(const LiveServerContext& ctx);

}  // namespace robot::bridge
