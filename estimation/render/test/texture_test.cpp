#include "estimation/render/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "estimation/render/procedural_texture.hpp"

using namespace robot::render;

TEST(Texture, BilinearBetweenTexelCentres) {
  Texture t(2, 2, {0, 255, 0, 255}, false);
  EXPECT_NEAR(t.sample_level(0, 0.5F, 0.5F), 0.0F, 1e-6);
  EXPECT_NEAR(t.sample_level(0, 1.5F, 0.5F), 1.0F, 1e-6);
  EXPECT_NEAR(t.sample_level(0, 1.0F, 1.0F), 0.5F, 1e-6);
}

TEST(Texture, MipLevelsAverageAwayFineDetail) {
  std::vector<std::uint8_t> checker(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) checker[static_cast<std::size_t>(y * 64 + x)] = ((x + y) % 2) ? 255 : 0;
  Texture t(64, 64, checker, true);
  EXPECT_EQ(t.level_count(), 7);
  EXPECT_NEAR(t.sample(10.3F, 20.7F, 3.0F), 0.5F, 0.01F);  // a 1-texel checker seen from afar is grey
}

TEST(ProceduralTexture, SeededMultiScaleAndNotFlat) {
  ProceduralTextureParams p;
  p.size_px = 128;
  p.seed = 5;
  const Texture a = make_procedural_texture(p), b = make_procedural_texture(p);
  p.seed = 6;
  const Texture c = make_procedural_texture(p);
  double var = 0, mean = 0, diff = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const double va = a.sample_level(0, x + 0.5F, y + 0.5F);
      ASSERT_EQ(va, static_cast<double>(b.sample_level(0, x + 0.5F, y + 0.5F)));
      diff += std::abs(va - static_cast<double>(c.sample_level(0, x + 0.5F, y + 0.5F)));
      mean += va;
      var += va * va;
    }
  mean /= 128 * 128;
  var = var / (128 * 128) - mean * mean;
  EXPECT_GT(std::sqrt(var), 0.08);  // real contrast
  EXPECT_GT(diff / (128 * 128), 0.05);  // another seed, another texture
}
