// libFuzzer target: arbitrary bytes into the Xbus parser, and every MTData2 it finds into the decoder.
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata2.hpp"
#include "drivers/xsens/xbus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robot::drivers::xsens;
  static XbusParser parser;  // persistent: state carries across inputs as it does on a live stream
  XbusMessage m;
  for (std::size_t i = 0; i < size; ++i) {
    if (!parser.push(data[i], m)) continue;
    if (m.mid == kMtData2) {
      MtData2 d;
      if (decode_mtdata2(m.data, m.length, d)) to_rep103(d);
    }
  }
  return 0;
}
