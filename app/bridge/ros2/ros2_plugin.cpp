// The entry point of librobotd_ros2.so (see ros2_plugin_api.hpp).
#include <cstdio>

#include "app/bridge/ros2/ros2_plugin_api.hpp"
#include "app/bridge/ros2/ros2_server.hpp"

extern "C" __attribute__((visibility("default"))) robot::bridge::LiveServer* robotd_make_ros2_server(
    const robot::app::Ros2Settings* settings, robot::bridge::LiveBus* bus, robot::bridge::TeleopSink* teleop, char* why,
    std::size_t why_size) {
  try {
    return new robot::bridge::ros2::Ros2Server(*settings, *bus, teleop);
  } catch (const std::exception& e) {
    std::snprintf(why, why_size, "%s", e.what());
  } catch (...) {
    std::snprintf(why, why_size, "unknown error");
  }
  return nullptr;
}
