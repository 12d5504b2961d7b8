#pragma once
// A Bumblebee2 sends its two cameras as one 16-bit stream: every 16-bit word is one pixel of each
// camera, the right camera's in the first byte. De-interleaving splits the stream into the two
// 8-bit images; which byte is which is the one thing that, wrong, swaps the pair (and turns every
// disparity negative), so it is a parameter, not a guess.
#include <cstdint>

namespace robot::drivers::dc1394 {

// src: height rows of width 16-bit words, src_stride bytes apart. left/right: width x height grey
// images, dst_stride bytes apart.
void deinterleave_stereo16(const std::uint8_t* src, int width, int height, int src_stride, bool right_first,
                           std::uint8_t* left, std::uint8_t* right, int dst_stride) noexcept;

}  // namespace robot::drivers::dc1394
