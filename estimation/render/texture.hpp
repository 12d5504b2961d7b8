#pragma once
// Grey textures (albedo 0..1 stored as 8 bits) with a mip chain, sampled trilinearly so that
// distant, finely textured surfaces average out instead of shimmering.
#include <cstdint>
#include <string>
#include <vector>

namespace robot::render {

class Texture {
 public:
  Texture() = default;
  // Takes an 8-bit grey image (row-major, width*height); builds the mip chain. `repeat`: wrap
  // coordinates (tiling floors and walls) rather than clamp (posters).
  Texture(int width, int height, std::vector<std::uint8_t> pixels, bool repeat);

  int width() const { return levels_.empty() ? 0 : levels_[0].w; }
  int height() const { return levels_.empty() ? 0 : levels_[0].h; }
  bool valid() const { return !levels_.empty(); }
  int level_count() const { return static_cast<int>(levels_.size()); }

  // Albedo in [0, 1] at texel coordinates (u, v) of level 0, with footprint log2 `lod` (>= 0).
  float sample(float u, float v, float lod) const;
  // Bilinear sample of one level (u, v in that level's texels).
  float sample_level(int level, float u, float v) const;

 private:
  struct Level {
    int w = 0, h = 0;
    std::vector<std::uint8_t> px;
  };
  std::vector<Level> levels_;
  bool repeat_ = true;
};

}  // namespace robot::render
