#pragma once
// The part of Mesa Imaging's libmesasr C API (libMesaSR.h / definesSR.h) that the SR3000 driver
// uses, declared here so that the build never needs Mesa's headers or library: the library is not
// redistributable and is loaded with dlopen at run time (mesa_library.hpp). hal_sim's fake
// libmesasr implements exactly these entry points. Layouts and enum values follow the public API.
#include <cstdint>

namespace robot::drivers::sr3000::mesa {

// The camera handle is an opaque pointer (CMesaDevice* in the C++ view of the header).
using SRCAM = void*;

// ModulationFrq: the SR3000's LED modulation frequencies; the distance full scale follows them.
enum ModulationFrq : int { MF_40MHz = 0, MF_30MHz, MF_21MHz, MF_20MHz, MF_19MHz, MF_LAST = 8 };

// AcquireMode bits (SR_SetMode). Fixed-pattern-noise correction should always be on.
enum AcquireMode : int { AM_COR_FIX_PTRN = 0x01, AM_MEDIAN = 0x04, AM_CONV_GRAY = 0x10 };

// One entry of SR_GetImageList's array. The header packs it to 4 bytes.
#pragma pack(push, 4)
struct ImgEntry {
  enum ImgType : int { IT_DISTANCE = 0, IT_AMPLITUDE = 1, IT_INTENSITY = 2, IT_CONF_MAP = 8, IT_UNDEFINED = 9 };
  enum DataType : int { DT_NONE = 0, DT_UCHAR, DT_CHAR, DT_USHORT, DT_SHORT, DT_UINT, DT_INT, DT_FLOAT, DT_DOUBLE };
  ImgType imgType;
  DataType dataType;
  void* data;
  std::uint16_t width;
  std::uint16_t height;
};
#pragma pack(pop)

// Entry points, as function pointer types. Return conventions (from the API documentation):
// SR_OpenUSB returns the number of cameras opened (<= 0 failed); SR_Acquire the bytes
// transferred (< 0 failed); the setters 0 or a negative error.
extern "C" {
using SR_OpenUSB_t = int (*)(SRCAM* cam, unsigned int serial_number);
using SR_Close_t = int (*)(SRCAM cam);
using SR_SetMode_t = int (*)(SRCAM cam, int mode);
using SR_SetModulationFrequency_t = int (*)(SRCAM cam, ModulationFrq frequency);
using SR_SetIntegrationTime_t = int (*)(SRCAM cam, unsigned char code);
using SR_GetIntegrationTime_t = unsigned char (*)(SRCAM cam);
using SR_SetAutoExposure_t = int (*)(SRCAM cam, unsigned char min_int_time, unsigned char max_int_time,
                                     unsigned char percent_over_pos, unsigned char desired_pos);
using SR_SetTimeout_t = void (*)(SRCAM cam, int ms);
using SR_Acquire_t = int (*)(SRCAM cam);
using SR_GetRows_t = unsigned int (*)(SRCAM cam);
using SR_GetCols_t = unsigned int (*)(SRCAM cam);
using SR_GetImage_t = void* (*)(SRCAM cam, unsigned char index);
using SR_GetImageList_t = int (*)(SRCAM cam, ImgEntry** list);
}

// SR_SetAutoExposure with min_int_time = 0xff turns automatic exposure off.
inline constexpr unsigned char kAutoExposureOff = 0xff;

}  // namespace robot::drivers::sr3000::mesa
