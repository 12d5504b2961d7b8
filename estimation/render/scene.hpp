#pragma once
// What the renderer draws: textured rectangles in the world frame (REP-103, z up). Boxes, walls,
// floors, posters and actors' body parts are all made of them.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "estimation/render/texture.hpp"

namespace robot::render {

struct TexturedRect {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // one corner
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX(); // unit edge direction
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY(); // unit edge direction, orthogonal to axis_u
  double size_u_m = 1, size_v_m = 1;
  int texture = 0;              // index into Scene::textures
  double texels_per_m = 256;    // texture scale on this surface
  double texture_offset_u = 0;  // shifts the texture so equal surfaces do not look identical
  double texture_offset_v = 0;
  float albedo_scale = 1.0F;    // per-surface tint
  std::uint32_t object_id = 0;  // for ground-truth masks (actors)
};

struct Scene {
  std::vector<Texture> textures;
  std::vector<TexturedRect> rects;  // static geometry
  float background_albedo = 0.75F;  // sky / far field where no surface is hit
};

// Six faces of a box with the given centre, half sizes and yaw (boxes stand on their bottom face).
void add_box(std::vector<TexturedRect>& out, const Eigen::Vector3d& centre, const Eigen::Vector3d& size_m, double yaw_rad,
             int texture, double texels_per_m, std::uint32_t object_id = 0, float albedo_scale = 1.0F);
// A vertical wall from (x0, y0) to (x1, y1), from z0 up to z1.
TexturedRect make_wall(double x0, double y0, double x1, double y1, double z0, double z1, int texture,
                       double texels_per_m);

// A level rectangle (floor or ceiling) over x0..x1, y0..y1 at height z.
TexturedRect make_floor(double x0, double y0, double x1, double y1, double z, int texture, double texels_per_m);

// Rigid transform of a rectangle (for moving actors).
TexturedRect transformed(const TexturedRect& r, const Eigen::Isometry3d& T);

}  // namespace robot::render
