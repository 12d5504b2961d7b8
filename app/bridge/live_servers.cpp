#include "app/bridge/live_server.hpp"
#include "app/config/config_error.hpp"

namespace robot::bridge {

std::vector<std::unique_ptr<LiveServer>> make_live_servers(const LiveServerContext& ctx) {
  std::vector<std::unique_ptr<LiveServer>> out;
  if (ctx.network.foxglove.enabled)
    throw app::ConfigError("", 0, 0, "network.foxglove.enabled", "this build has no Foxglove server yet");
  if (ctx.network.ros2.enabled)
    throw app::ConfigError("", 0, 0, "network.ros2.enabled", "this build has no ROS 2 link yet");
  return out;
}

}  // namespace robot::bridge
