#include "estimation/articulated_tracking/template_renderer.hpp"

#include <cmath>

namespace robot::articulated {

namespace {
constexpr std::uint32_t kLinkIdBase = 1;  // object id of link l in the render: 1 + l (0: nothing)
}

void TemplateRenderer::configure(const ArmModel& model, const TemplateParams& p) {
  m_ = &model;
  p_ = p;
  p_.template_px |= 1;
  renderer_.configure(model.camera, arm_rect_count(model));
  renderer_.set_outputs(/*depth=*/true, /*incidence=*/false, /*object_ids=*/true);
  scene_.textures.clear();
  scene_.textures.push_back(render::make_procedural_texture(model.texture));
  scene_.rects.clear();
  scene_.background_albedo = 0.0F;
  rects_.clear();
  rects_.reserve(arm_rect_count(model));
  views_.assign(model.features.size(), FeatureView{});
  tsize_ = static_cast<std::size_t>(p_.template_px) * static_cast<std::size_t>(p_.template_px);
  templates_.assign(model.features.size() * tsize_, 0.0F);
  masks_.assign(model.features.size() * tsize_, 0.0F);
  T_cam_world_ = model.T_world_cam.inverse();
}

void TemplateRenderer::render(const ArmKinematics& kin, const double* q, const double* lengths) {
  const ArmModel& m = *m_;
  rects_.clear();
  append_arm_rects(m, q, lengths, 0, kLinkIdBase, 1, rects_);
  renderer_.render(scene_, rects_, m.T_world_cam);
  const int W = renderer_.width(), H = renderer_.height(), T = p_.template_px, half = T / 2;
  const std::vector<float>& albedo = renderer_.albedo();
  const std::vector<float>& depth = renderer_.depth_z_m();
  const std::vector<std::uint32_t>& ids = renderer_.object_id();
  const Eigen::Vector3d cam = m.T_world_cam.translation();
  auto at = [W](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x); };
  for (int f = 0; f < m.feature_count(); ++f) {
    FeatureView& v = views_[static_cast<std::size_t>(f)];
    v = FeatureView{};
    const Eigen::Vector3d P = kin.feature_world(f);
    const Eigen::Vector3d pc = T_cam_world_ * P;
    if (!renderer_.camera().project(pc, v.pixel)) continue;
    v.depth_m = pc.z();
    v.cx = static_cast<int>(std::lround(v.pixel.x()));
    v.cy = static_cast<int>(std::lround(v.pixel.y()));
    const int lo = half + 1 + p_.margin_px;
    if (v.cx < lo || v.cy < lo || v.cx >= W - lo || v.cy >= H - lo) continue;
    v.on_screen = true;
    const Eigen::Vector3d to_cam = (cam - P).normalized();
    if (kin.feature_normal_world(f).dot(to_cam) < p_.min_face_cos) continue;
    // The feature is seen if the nearest surface at its pixel is its own point.
    const std::size_t i = at(v.cx, v.cy);
    const std::uint32_t own = kLinkIdBase + static_cast<std::uint32_t>(m.features[static_cast<std::size_t>(f)].link);
    if (std::abs(depth[i] - pc.z()) > p_.depth_tolerance_m || ids[i] != own) {
      v.self_occluded = true;
      continue;
    }
    v.visible = true;
    float* tpl = &templates_[static_cast<std::size_t>(f) * tsize_];
    float* mask = &masks_[static_cast<std::size_t>(f) * tsize_];
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x) {
        const int ix = v.cx - half + x, iy = v.cy - half + y;
        const std::size_t k = at(ix, iy);
        tpl[y * T + x] = 255.0F * albedo[k];
        const bool inside = ids[k] != 0 && ids[k - 1] != 0 && ids[k + 1] != 0 && ids[k - static_cast<std::size_t>(W)] != 0 &&
                            ids[k + static_cast<std::size_t>(W)] != 0;
        mask[y * T + x] = inside ? 1.0F : 0.0F;
      }
  }
}

}  // namespace robot::articulated
