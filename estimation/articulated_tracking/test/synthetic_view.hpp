#pragma once
// Renders what the camera of a test arm sees: a textured wall behind, the arm at given joint
// angles, optionally a textured box in front of it; grey with sensor noise.
#include <cstdint>
#include <vector>

#include "estimation/articulated_tracking/arm_model.hpp"
#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/renderer.hpp"

namespace robot::articulated::test {

class SyntheticView {
 public:
  explicit SyntheticView(const ArmModel& m) : m_(m) {
    scene_.textures.push_back(render::make_procedural_texture(m.texture));
    render::ProceduralTextureParams wall;
    wall.seed = 402;
    wall.base_period_px = 128;
    wall.mean = 0.7;
    wall.contrast = 0.15;
    scene_.textures.push_back(render::make_procedural_texture(wall));
    render::ProceduralTextureParams crate;
    crate.seed = 404;
    crate.base_period_px = 40;
    crate.mean = 0.6;
    crate.contrast = 0.35;
    crate.stripes = 12;
    scene_.textures.push_back(render::make_procedural_texture(crate));
    scene_.rects.push_back(render::make_wall(3.5, 3, 3.5, -3, -2, 3, 1, 150));
    renderer_.configure(m.camera, 64 + arm_rect_count(m));
    image_.assign(static_cast<std::size_t>(m.camera.width * m.camera.height), 0);
  }
  // occluder_y_m: if finite, a 0.4 m box at x = 1.4 m centred on this y.
  const std::vector<std::uint8_t>& render(const double* q, const double* lengths, double occluder_y_m = 1e9,
                                          std::uint64_t seed = 1) {
    rects_.clear();
    append_arm_rects(m_, q, lengths, 0, 1, 0, rects_);
    if (occluder_y_m < 1e8) render::add_box(rects_, {1.4, occluder_y_m, -0.5}, {0.3, 0.4, 1.6}, 0.0, 2, 500, 9);
    renderer_.render(scene_, rects_, m_.T_world_cam);
    renderer_.to_grey(image_.data(), m_.camera.width, 1.0F, 0.0F, 1.5F, seed);
    return image_;
  }

 private:
  ArmModel m_;
  render::Scene scene_;
  render::Renderer renderer_;
  std::vector<render::TexturedRect> rects_;
  std::vector<std::uint8_t> image_;
};

}  // namespace robot::articulated::test
