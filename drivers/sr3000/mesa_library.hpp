#pragma once
// libmesasr loaded at run time with dlopen: Mesa's library is not redistributable, so the build
// never links it, and a robot without it still starts (and says which file it looked for). The
// same loader opens hal_sim's fake libmesasr.so by path in tests and HIL runs.
#include <string>

#include "drivers/sr3000/mesa_api.hpp"

namespace robot::drivers::sr3000 {

class MesaLibrary {
 public:
  MesaLibrary() = default;
  MesaLibrary(const MesaLibrary&) = delete;
  MesaLibrary& operator=(const MesaLibrary&) = delete;
  ~MesaLibrary();

  // Opens the library (a path, or a bare name searched by the dynamic loader) and resolves every
  // entry point. On failure returns false and error() names the library and what is wrong.
  bool load(const std::string& path);
  bool loaded() const { return handle_ != nullptr; }
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }

  mesa::SR_OpenUSB_t open_usb = nullptr;
  mesa::SR_Close_t close = nullptr;
  mesa::SR_SetMode_t set_mode = nullptr;
  mesa::SR_SetModulationFrequency_t set_modulation_frequency = nullptr;
  mesa::SR_SetIntegrationTime_t set_integration_time = nullptr;
  mesa::SR_GetIntegrationTime_t get_integration_time = nullptr;  // optional: reads back auto exposure
  mesa::SR_SetAutoExposure_t set_auto_exposure = nullptr;
  mesa::SR_SetTimeout_t set_timeout = nullptr;
  mesa::SR_Acquire_t acquire = nullptr;
  mesa::SR_GetRows_t get_rows = nullptr;
  mesa::SR_GetCols_t get_cols = nullptr;
  mesa::SR_GetImage_t get_image = nullptr;
  mesa::SR_GetImageList_t get_image_list = nullptr;

 private:
  void unload();
  void* handle_ = nullptr;
  std::string path_;
  std::string error_;
};

}  // namespace robot::drivers::sr3000
