#include "app/bridge/live_server.hpp"
#include "app/config/config_error.hpp"
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>

#include "app/bridge/ros2/ros2_plugin_api.hpp"
#if ROBOT_WITH_FOXGLOVE
#include "app/bridge/foxglove/foxglove_server.hpp"
#endif

namespace robot::bridge {

namespace {
// $ROBOTD_PLUGIN_DIR, else <exe>/../lib/robotd: the build tree and the installed layout alike.
std::string plugin_dir() {
  if (const char* env = std::getenv("ROBOTD_PLUGIN_DIR"); env && *env) return env;
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  const std::string exe = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("./robotd");
  const std::size_t slash = exe.find_last_of('/');
  return (slash == std::string::npos ? std::string(".") : exe.substr(0, slash)) + "/../lib/robotd";
}

[[maybe_unused]] std::unique_ptr<LiveServer> load_ros2_server(const LiveServerContext& ctx) {
  const std::string path = plugin_dir() + "/librobotd_ros2.so";
  // Never unloaded: the server's code must outlive it.
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    throw app::ConfigError("", 0, 0, "network.ros2.enabled", "cannot load the ROS 2 link " + path + " (" + (e ? e : "?") + ")");
  }
  auto make = reinterpret_cast<MakeRos2ServerFn>(dlsym(h, kMakeRos2ServerSymbol));
  if (!make) throw app::ConfigError("", 0, 0, "network.ros2.enabled", path + " has no " + kMakeRos2ServerSymbol);
  char why[512] = "";
  LiveServer* s = make(&ctx.network.ros2, &ctx.bus, ctx.teleop, why, sizeof why);
  if (!s) throw app::ConfigError("", 0, 0, "network.ros2", path + ": " + why);
  return std::unique_ptr<LiveServer>(s);
}
}  // namespace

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
    out.push_back(load_ros2_server(ctx));
#else
    throw app::ConfigError("", 0, 0, "network.ros2.enabled",
                           "this build has no ROS 2 link (built without Cyclone DDS, cyclonedds-dev: "
                           "run ./scripts/dev setup and rebuild)");
#endif
  }
  return out;
}

}  // namespace robot::bridge
