#pragma once
// Reads a photograph (PNG or JPEG, by its signature) as 8-bit grey, with libpng and libjpeg
// directly: robotd links neither OpenCV's image codecs nor the ~120 libraries they pull in, so it
// starts (and takes its signal handling) in milliseconds.
#include <cstdint>
#include <string>
#include <vector>

namespace robot::sim {

struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major
};

// Empty string, or why the file could not be read (missing, not PNG/JPEG, corrupt).
std::string load_grey_image(const std::string& path, GreyImage& out);

// Downscales by `scale` (< 1): each output pixel is the mean of the source area it covers,
// partial pixels weighted by their overlap (no aliasing of fine texture).
GreyImage shrink_by_area(const GreyImage& in, double scale);

}  // namespace robot::sim
