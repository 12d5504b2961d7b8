// robotd's FireWire IIDC plugin: the mono camera and the Bumblebee2 on libdc1394. Each device owns
// its bus handle (a dc1394 context of its own), so two cameras never share set-up state.
#include <cstdio>
#include <string_view>

#include "app/camera_plugins/camera_plugin_api.hpp"
#include "drivers/dc1394/bumblebee2_camera.hpp"
#include "drivers/dc1394/dc1394_camera.hpp"
#include "drivers/dc1394/libdc1394_bus.hpp"

namespace {

using namespace robot;

// A device together with the libdc1394 bus it talks through (the bus is made first, freed last).
template <typename Device, typename Interface, typename Params, typename Lease>
class WithBus final : public Interface {
 public:
  WithBus(const Params& p, const hal::Clock& clock) : device_(p, bus_, clock) {}
  const char* name() const noexcept override { return device_.name(); }
  hal::Status configure() noexcept override { return device_.configure(); }
  hal::Status activate() noexcept override { return device_.activate(); }
  hal::Status deactivate() noexcept override { return device_.deactivate(); }
  hal::DeviceState state() const noexcept override { return device_.state(); }
  std::span<const hal::NamedCounter> counters() const noexcept override { return device_.counters(); }
  hal::Status read(Lease& out) noexcept override { return device_.read(out); }

 private:
  drivers::dc1394::LibDc1394Bus bus_;
  Device device_;
};

}  // namespace

ROBOTD_PLUGIN_EXPORT hal::CameraDevice* robotd_make_camera(const char* driver, const void* params, const hal::Clock* clock,
                                                         char* why, std::size_t why_size) {
  if (std::string_view(driver) != "dc1394" || !clock) {
    std::snprintf(why, why_size, "the dc1394 plugin has no mono driver '%s'", driver);
    return nullptr;
  }
  try {
    return new WithBus<drivers::dc1394::Dc1394Camera, hal::CameraDevice, drivers::dc1394::Dc1394Params, hal::ImagePool::Lease>(
        *static_cast<const drivers::dc1394::Dc1394Params*>(params), *clock);
  } catch (...) {
    std::snprintf(why, why_size, "out of memory");
    return nullptr;
  }
}

ROBOTD_PLUGIN_EXPORT hal::StereoCameraDevice* robotd_make_stereo_camera(const char* driver, const void* params,
                                                                      const hal::Clock* clock, char* why, std::size_t why_size) {
  if (std::string_view(driver) != "bumblebee2" || !clock) {
    std::snprintf(why, why_size, "the dc1394 plugin has no stereo driver '%s'", driver);
    return nullptr;
  }
  try {
    return new WithBus<drivers::dc1394::Bumblebee2Camera, hal::StereoCameraDevice, drivers::dc1394::Bumblebee2Params,
                       hal::StereoPool::Lease>(*static_cast<const drivers::dc1394::Bumblebee2Params*>(params), *clock);
  } catch (...) {
    std::snprintf(why, why_size, "out of memory");
    return nullptr;
  }
}
