#include "app/bridge/live_server.hpp"
#include "app/config/config_error.hpp"
#if ROBOT_WITH_ROS2
#include "app/bridge/ros2/ros2_server.hpp"
#endif
#if ROBOT_WITH_FOXGLOVE
#include "app/bridge/foxglove/foxglove_server.hpp"
#endif

namespace robot::bridge {

std::vector<std::unique_ptr<LiveServer>> make_live_servers(const LiveServerContext& ctx) {
  std::vector<std::unique_ptr<LiveServer>> out;
  if (ctx.network.foxglove.enabled) {
#if ROBOT_WITH_FOXGLOVE
    out.push_back(std::make_unique<FoxgloveServer>(ctx.network.foxglove, ctx.bus, ctx.teleop));
#else
    throw app::ConfigError("", 0, 0, "network.foxglove.enabled",
                           "this build has no Foxglove server (built without websocketpp/asio/nlohmann-json: "
                           "run ./scripts/dev setup and rebuild)");
#endif
  }
  if (ctx.network.ros2.enabled) {
#if ROBOT_WITH_ROS2
    out.push_back(std::make_unique<ros2::Ros2Server>(ctx.network.ros2, ctx.bus, ctx.teleop));
#else
    throw app::ConfigError("", 0, 0, "network.ros2.enabled",
                           "this build has no ROS 2 link (built without Cyclone DDS, cyclonedds-dev: "
                           "run ./scripts/dev setup and rebuild)");
#endif
  }
  return out;
}

}  // namespace robot::bridge
