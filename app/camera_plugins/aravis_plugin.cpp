// robotd's GigE Vision plugin: the Aravis driver behind the camera plugin entry point.
#include <cstdio>

#include "app/camera_plugins/camera_plugin_api.hpp"
#include "drivers/aravis/aravis_camera.hpp"

ROBOTD_PLUGIN_EXPORT robot::hal::CameraDevice* robotd_make_camera(const char* driver, const void* params,
                                                                const robot::hal::Clock*, char* why, std::size_t why_size) {
  if (std::string_view(driver) != "aravis") {
    std::snprintf(why, why_size, "the Aravis plugin has no driver '%s'", driver);
    return nullptr;
  }
  try {
    // Aravis stamps frames itself (its own clock conversion), so the robot's clock is not needed.
    return new robot::drivers::aravis::AravisCamera(*static_cast<const robot::drivers::aravis::AravisParams*>(params));
  } catch (...) {
    std::snprintf(why, why_size, "out of memory");
    return nullptr;
  }
}
