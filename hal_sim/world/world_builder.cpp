#include "hal_sim/world/world_builder.hpp"

#include "hal_sim/world/photo_loader.hpp"


#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace robot::sim {

std::string default_image_dir() {
  if (const char* d = std::getenv("ROBOTD_IMAGE_DIR")) return d;
  return "/usr/share/doc/opencv-doc/examples/data";
}

int texture_index(const WorldSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.textures.size(); ++i)
    if (spec.textures[i].name == name) return static_cast<int>(i);
  throw WorldError("unknown texture '" + name + "'");
}

namespace {
render::Texture load_photo(const std::string& dir, const std::string& file) {
  const std::string path = file.find('/') == std::string::npos ? dir + "/" + file : file;
  GreyImage grey;
  const std::string err = load_grey_image(path, grey);
  if (!err.empty()) throw WorldError("texture image '" + path + "': " + err);
  // Keep textures to a sensible size; the mip chain handles distance.
  const int longest = std::max(grey.width, grey.height);
  if (longest > 1024) grey = shrink_by_area(grey, 1024.0 / longest);
  return render::Texture(grey.width, grey.height, std::move(grey.pixels), /*repeat=*/false);
}

double texels_per_m(const WorldSpec& spec, const std::string& name) {
  return spec.textures[static_cast<std::size_t>(texture_index(spec, name))].texels_per_m;
}
}  // namespace

render::Scene build_world(const WorldSpec& spec, const std::string& image_dir) {
  render::Scene scene;
  scene.background_albedo = spec.background_albedo;
  for (const TextureSpec& t : spec.textures)
    scene.textures.push_back(t.image.empty() ? render::make_procedural_texture(t.procedural) : load_photo(image_dir, t.image));

  if (!spec.floor_texture.empty()) {
    scene.rects.push_back(render::make_floor(spec.floor_min_m[0], spec.floor_min_m[1], spec.floor_max_m[0], spec.floor_max_m[1], 0.0,
                                             texture_index(spec, spec.floor_texture), texels_per_m(spec, spec.floor_texture)));
  }
  if (!spec.ceiling_texture.empty()) {
    render::TexturedRect c = render::make_floor(spec.floor_min_m[0], spec.floor_min_m[1], spec.floor_max_m[0], spec.floor_max_m[1],
                                                spec.ceiling_height_m, texture_index(spec, spec.ceiling_texture),
                                                texels_per_m(spec, spec.ceiling_texture));
    c.albedo_scale = 0.9F;
    scene.rects.push_back(c);
  }
  for (const WallSpec& w : spec.walls)
    scene.rects.push_back(render::make_wall(w.from_m[0], w.from_m[1], w.to_m[0], w.to_m[1], 0.0, w.height_m,
                                            texture_index(spec, w.texture), texels_per_m(spec, w.texture)));
  for (const BoxSpec& b : spec.boxes)
    render::add_box(scene.rects, {b.centre_m[0], b.centre_m[1], b.centre_m[2]}, {b.size_m[0], b.size_m[1], b.size_m[2]},
                    b.yaw_rad, texture_index(spec, b.texture), texels_per_m(spec, b.texture));
  for (const PosterSpec& p : spec.posters) {
    // The picture faces facing_yaw; seen from the front, u runs to the viewer's right, v downwards.
    const Eigen::Vector3d facing(std::cos(p.facing_yaw_rad), std::sin(p.facing_yaw_rad), 0);
    const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(facing);  // the viewer's right
    render::TexturedRect r;
    r.axis_u = right;
    r.axis_v = -Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c(p.centre_m[0], p.centre_m[1], p.centre_m[2]);
    r.origin = c - 0.5 * p.size_m[0] * r.axis_u - 0.5 * p.size_m[1] * r.axis_v + 0.005 * facing;
    r.size_u_m = p.size_m[0];
    r.size_v_m = p.size_m[1];
    r.texture = texture_index(spec, p.texture);
    const render::Texture& tex = scene.textures[static_cast<std::size_t>(r.texture)];
    r.texels_per_m = tex.width() / p.size_m[0];  // the whole photograph across the poster
    scene.rects.push_back(r);
  }
  for (const StairsSpec& s : spec.stairs) {
    const double c = std::cos(s.direction_yaw_rad), sn = std::sin(s.direction_yaw_rad);
    for (int i = 0; i < s.steps; ++i) {
      const double along = (i + 0.5) * s.run_m;
      const double h = (i + 1) * s.rise_m;
      render::add_box(scene.rects, {s.start_m[0] + c * along, s.start_m[1] + sn * along, 0.5 * h},
                      {s.run_m, s.width_m, h}, s.direction_yaw_rad, texture_index(spec, s.texture),
                      texels_per_m(spec, s.texture), 0, 0.8F + 0.04F * static_cast<float>(i % 3));
    }
  }
  return scene;
}

}  // namespace robot::sim
