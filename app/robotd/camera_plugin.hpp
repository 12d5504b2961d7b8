#pragma once
// Loads a camera plugin (app/camera_plugins) and makes a device through it. The plugin is looked
// for in $ROBOTD_PLUGIN_DIR, then in <exe>/../lib/robotd (the build tree and the installed layout
// alike). Plugins are never unloaded: their devices and counter names live as long as robotd.
#include <memory>
#include <string>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"

namespace robot::app {

// Null, with why naming the plugin file and what the loader said, when it cannot.
std::unique_ptr<hal::CameraDevice> make_plugin_camera(const std::string& plugin, const std::string& driver, const void* params,
                                                      const hal::Clock& clock, std::string& why);
std::unique_ptr<hal::StereoCameraDevice> make_plugin_stereo_camera(const std::string& plugin, const std::string& driver,
                                                                   const void* params, const hal::Clock& clock, std::string& why);

// <exe>/../lib/<sub> (sub e.g. "robotd" or "fake_mesasr"): where robotd's own libraries sit.
std::string robotd_library_dir(const std::string& sub);

}  // namespace robot::app
