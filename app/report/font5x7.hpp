#pragma once
// Glyphs for ASCII 32..126, five columns each, bit 0 the top row (bit 7 holds descenders).
#include <cstdint>

namespace robot::app {
extern const std::uint8_t kFont5x7[95][5];
}
