#pragma once
// The ROS 2 link is a plugin (lib/robotd/librobotd_ros2.so) that robotd loads only when it is
// switched on: Cyclone DDS brings libssl, libcrypto and iceoryx, whose loading before robotd's
// first instruction would leave a window in which a SIGTERM kills it unhandled (robotd blocks its
// signals in its pre-init; it maps only libc and libm). The entry point makes the server.
#include <cstddef>

#include "app/bridge/live_server.hpp"

namespace robot::bridge {

// Null, with why written to `why`, when the server cannot be made.
using MakeRos2ServerFn = LiveServer* (*)(const app::Ros2Settings* settings, LiveBus* bus, TeleopSink* teleop, char* why,
                                         std::size_t why_size);
inline constexpr const char* kMakeRos2ServerSymbol = "robotd_make_ros2_server";

}  // namespace robot::bridge
