#pragma once
// A float image owned by an estimator (allocated once, at configure time).
#include <cstddef>
#include <vector>

namespace robot::vision {

struct ImageF32 {
  int width = 0, height = 0;
  std::vector<float> pixels;

  void resize(int w, int h) {
    width = w;
    height = h;
    pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0F);
  }
  float* row(int y) { return pixels.data() + static_cast<std::ptrdiff_t>(y) * width; }
  const float* row(int y) const { return pixels.data() + static_cast<std::ptrdiff_t>(y) * width; }
  float at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
};

}  // namespace robot::vision
