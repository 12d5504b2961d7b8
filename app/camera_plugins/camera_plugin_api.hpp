#pragma once
// The entry points of robotd's camera plugins. The GigE (Aravis) and FireWire (libdc1394) drivers
// pull in large shared libraries (GLib, GObject, GIO, libxml2, libraw1394...): linked into robotd
// they would add tens of milliseconds of dynamic loading before robotd's first instruction, the
// window in which a stop signal still kills it, and a robot without them installed could not start
// robotd at all. So each is a plugin (lib/robotd/librobotd_<name>.so beside bin/), loaded with
// dlopen only when a robot file names its driver; a missing plugin or library is a clear error.
// The plugin and robotd are built together from the same headers (same compiler, same flags), so
// the parameter structs and the HAL interfaces cross the boundary as they are.
#include <cstddef>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"

namespace robot::app {

// Makes the device for `driver` from its parameter struct (drivers::aravis::AravisParams for
// "aravis", drivers::dc1394::Dc1394Params for "dc1394", drivers::dc1394::Bumblebee2Params for
// "bumblebee2"). Null, with why filled in, when it cannot. The device is deleted by its owner
// through the virtual destructor (the plugin is never unloaded).
using MakeCameraFn = hal::CameraDevice* (*)(const char* driver, const void* params, const hal::Clock* clock, char* why,
                                            std::size_t why_size);
using MakeStereoCameraFn = hal::StereoCameraDevice* (*)(const char* driver, const void* params, const hal::Clock* clock,
                                                        char* why, std::size_t why_size);
inline constexpr const char* kMakeCameraSymbol = "robotd_make_camera";
inline constexpr const char* kMakeStereoCameraSymbol = "robotd_make_stereo_camera";

}  // namespace robot::app

#define ROBOTD_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
