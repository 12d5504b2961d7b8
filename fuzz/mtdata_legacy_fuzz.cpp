// libFuzzer target: arbitrary payloads into the legacy MTData (0x32) decoder and the frame conversion.
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata_legacy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  robot::drivers::xsens::MtData2 d;
  if (robot::drivers::xsens::decode_mtdata_legacy(data, size, d)) robot::drivers::xsens::to_rep103(d);
  return 0;
}
