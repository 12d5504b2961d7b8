#pragma once
// Seeded, tileable, natural-looking textures: fractal value noise (detail at every octave, so
// corner detectors and SIFT find features at several scales) with optional speckles and stripes.
#include <cstdint>

#include "estimation/render/texture.hpp"

namespace robot::render {

struct ProceduralTextureParams {
  int size_px = 512;            // square tile
  std::uint64_t seed = 1;
  int octaves = 6;
  double base_period_px = 128;  // the coarsest noise wavelength
  double persistence = 0.55;    // amplitude ratio between octaves
  double mean = 0.5;            // albedo
  double contrast = 0.35;       // albedo deviation at +-1 noise
  int speckles = 400;           // small dark/bright blobs
  double speckle_radius_px = 3;
  int stripes = 0;              // thin lines, like planks, bricks or window frames
};

Texture make_procedural_texture(const ProceduralTextureParams& p);

}  // namespace robot::render
