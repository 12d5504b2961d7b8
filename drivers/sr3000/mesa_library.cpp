#include "drivers/sr3000/mesa_library.hpp"

#include <dlfcn.h>

namespace robot::drivers::sr3000 {

namespace {
template <typename Fn>
bool resolve(void* handle, const char* symbol, Fn& out) {
  dlerror();  // clear: a symbol may legitimately be null, so dlerror() is the test
  void* p = dlsym(handle, symbol);
  if (dlerror() != nullptr || p == nullptr) return false;
  out = reinterpret_cast<Fn>(p);
  return true;
}
}  // namespace

MesaLibrary::~MesaLibrary() { unload(); }

void MesaLibrary::unload() {
  if (handle_) dlclose(handle_);
  handle_ = nullptr;
}

bool MesaLibrary::load(const std::string& path) {
  unload();
  path_ = path;
  error_.clear();
  // RTLD_NOW: a library missing an entry point fails here, at start-up, not in the first frame.
  // RTLD_LOCAL: Mesa's symbols stay out of the global namespace.
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* why = dlerror();
    error_ = "cannot load the SR3000 library libmesasr from '" + path + "': " + (why ? why : "unknown dlopen error") +
             " (install Mesa's libmesasr, or set the robot file's tof.library to its path)";
    return false;
  }
  struct Entry {
    const char* name;
    bool ok;
  };
  const Entry entries[] = {
      {"SR_OpenUSB", resolve(handle_, "SR_OpenUSB", open_usb)},
      {"SR_Close", resolve(handle_, "SR_Close", close)},
      {"SR_SetMode", resolve(handle_, "SR_SetMode", set_mode)},
      {"SR_SetModulationFrequency", resolve(handle_, "SR_SetModulationFrequency", set_modulation_frequency)},
      {"SR_SetIntegrationTime", resolve(handle_, "SR_SetIntegrationTime", set_integration_time)},
      {"SR_SetAutoExposure", resolve(handle_, "SR_SetAutoExposure", set_auto_exposure)},
      {"SR_SetTimeout", resolve(handle_, "SR_SetTimeout", set_timeout)},
      {"SR_Acquire", resolve(handle_, "SR_Acquire", acquire)},
      {"SR_GetRows", resolve(handle_, "SR_GetRows", get_rows)},
      {"SR_GetCols", resolve(handle_, "SR_GetCols", get_cols)},
      {"SR_GetImage", resolve(handle_, "SR_GetImage", get_image)},
      {"SR_GetImageList", resolve(handle_, "SR_GetImageList", get_image_list)},
  };
  for (const Entry& e : entries)
    if (!e.ok) {
      error_ = "the SR3000 library '" + path + "' lacks the libmesasr entry point " + e.name;
      unload();
      return false;
    }
  if (!resolve(handle_, "SR_GetIntegrationTime", get_integration_time)) get_integration_time = nullptr;
  return true;
}

}  // namespace robot::drivers::sr3000
