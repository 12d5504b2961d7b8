#include "hal_sim/world/arm_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal_sim/world/world_builder.hpp"

namespace robot::sim {

namespace {
// The texture offset render::add_box gives a box centred at `c` in its own frame.
double add_box_offset(const Eigen::Vector3d& c, double tpm) {
  std::vector<render::TexturedRect> faces;
  render::add_box(faces, c, {0.1, 0.1, 0.1}, 0.0, 0, tpm);
  return faces.front().texture_offset_u;
}
}  // namespace

articulated::ArmModel arm_model_of(const WorldSpec& world, std::size_t i) {
  const ArmSpec& a = world.arms[i];
  articulated::ArmModel m;
  m.name = "arm" + std::to_string(i);
  m.T_world_base.translation() = Eigen::Vector3d(a.base_m[0], a.base_m[1], a.base_m[2]);
  m.T_world_base.linear() = Eigen::AngleAxisd(a.base_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const TextureSpec& tex = world.textures[static_cast<std::size_t>(texture_index(world, a.texture))];
  m.texture = tex.procedural;
  m.texels_per_m = tex.texels_per_m;
  constexpr double kMargin = 30.0 * std::numbers::pi / 180.0;  // the limits leave room beyond the motion
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    articulated::JointModel jm;
    jm.name = "joint" + std::to_string(j);
    // Joint 0 turns the arm about the vertical; the others pitch their link up (about -y).
    jm.axis = j == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(0, -1, 0);
    const ArmJointSpec& js = a.joints[j];
    jm.min_rad = std::max(-std::numbers::pi, js.offset_rad - js.amplitude_rad - kMargin);
    jm.max_rad = std::min(std::numbers::pi, js.offset_rad + js.amplitude_rad + kMargin);
    m.joints.push_back(jm);
  }
  for (std::size_t l = 0; l < a.link_lengths_m.size(); ++l) {
    articulated::LinkModel lk;
    lk.joint = static_cast<int>(l + 1);
    lk.length_m = a.link_lengths_m[l];
    lk.width_m = a.link_width_m * (1.0 - 0.15 * static_cast<double>(l));
    lk.housing_width_m = 1.25 * lk.width_m;
    lk.housing_length_m = 1.2 * a.link_width_m;
    lk.albedo_scale = 0.8F + 0.15F * static_cast<float>(l);
    lk.housing_albedo_scale = 0.6F;
    lk.texture_offset = add_box_offset({0.5 * lk.length_m, 0, 0}, m.texels_per_m);
    lk.housing_texture_offset = add_box_offset({lk.length_m, 0, 0}, m.texels_per_m) + 17.0 * m.texels_per_m;
    m.links.push_back(lk);
  }
  articulated::add_default_features(m, 3);
  return m;
}

}  // namespace robot::sim
