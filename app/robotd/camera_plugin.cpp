#include "app/robotd/camera_plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>

#include "app/camera_plugins/camera_plugin_api.hpp"

namespace robot::app {

namespace {

void* open_plugin(const std::string& plugin, std::string& path, std::string& why) {
  const char* env = std::getenv("ROBOTD_PLUGIN_DIR");
  const std::string dir = env && *env ? std::string(env) : robotd_library_dir("robotd");
  path = dir + "/librobotd_" + plugin + ".so";
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    why = "cannot load camera plugin " + path + " (" + (e ? e : "unknown error") +
          "); it is built only where its library is installed (./scripts/dev setup) and installed to <prefix>/lib/robotd";
  }
  return h;
}

template <typename Fn>
Fn find_entry(void* h, const char* symbol, const std::string& path, std::string& why) {
  void* s = dlsym(h, symbol);
  if (!s) why = "camera plugin " + path + " has no " + symbol;
  return reinterpret_cast<Fn>(s);
}

}  // namespace

std::string robotd_library_dir(const std::string& sub) {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  std::string exe = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string(".");
  const std::size_t slash = exe.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : exe.substr(0, slash);
  return dir + "/../lib/" + sub;
}

namespace {
// Loads `plugin`, finds its entry point `symbol` and makes the device through it.
template <typename Device, typename MakeFn>
std::unique_ptr<Device> make_through_plugin(const std::string& plugin, const char* symbol, const std::string& driver,
                                            const void* params, const hal::Clock& clock, std::string& why) {
  std::string path;
  void* h = open_plugin(plugin, path, why);
  if (!h) return nullptr;
  auto make = find_entry<MakeFn>(h, symbol, path, why);
  if (!make) return nullptr;
  char msg[512] = "";
  Device* dev = make(driver.c_str(), params, &clock, msg, sizeof msg);
  if (!dev) why = path + ": " + msg;
  return std::unique_ptr<Device>(dev);
}
}  // namespace

std::unique_ptr<hal::CameraDevice> make_plugin_camera(const std::string& plugin, const std::string& driver, const void* params,
                                                      const hal::Clock& clock, std::string& why) {
  return make_through_plugin<hal::CameraDevice, MakeCameraFn>(plugin, kMakeCameraSymbol, driver, params, clock, why);
}

std::unique_ptr<hal::StereoCameraDevice> make_plugin_stereo_camera(const std::string& plugin, const std::string& driver,
                                                                   const void* params, const hal::Clock& clock, std::string& why) {
  return make_through_plugin<hal::StereoCameraDevice, MakeStereoCameraFn>(plugin, kMakeStereoCameraSymbol, driver, params, clock, why);
}

}  // namespace robot::app
