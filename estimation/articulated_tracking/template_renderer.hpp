#pragma once
// Renders the arm model at a predicted configuration (estimation/render, the same rasteriser the
// simulator uses) and cuts a fixed-size template around each feature's expected place. The
// rendered depth decides visibility: a feature is visible only if its own depth matches the
// z-buffer there (else another part of the arm is in front of it: self-occlusion) and its face
// looks at the camera; features whose template would leave the image are skipped. Each template
// comes with a mask of the pixels the arm covers (shrunk by one pixel, so that edge pixels the
// renderer blends with its background do not count). Allocates in configure() only.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "estimation/articulated_tracking/arm_kinematics.hpp"
#include "estimation/render/renderer.hpp"

namespace robot::articulated {

struct FeatureView {
  bool on_screen = false;      // the template fits in the image
  bool visible = false;        // on screen, facing the camera and not hidden by the arm itself
  bool self_occluded = false;  // on screen and facing, but another part of the arm is in front
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // expected place in the (distorted) image
  int cx = 0, cy = 0;          // integer pixel the template is centred on
  double depth_m = 0;
};

struct TemplateParams {
  int template_px = 11;
  double depth_tolerance_m = 0.008;
  double min_face_cos = 0.2;   // faces seen more edge-on than this give no feature
  int margin_px = 2;           // keep templates this far inside the image
};

class TemplateRenderer {
 public:
  void configure(const ArmModel& model, const TemplateParams& p);
  // Renders the model posed as `kin` says (kin.update() already called with the same q, lengths).
  void render(const ArmKinematics& kin, const double* q, const double* lengths);
  const FeatureView& view(int f) const { return views_[static_cast<std::size_t>(f)]; }
  const float* template_of(int f) const { return &templates_[static_cast<std::size_t>(f) * tsize_]; }
  const float* mask_of(int f) const { return &masks_[static_cast<std::size_t>(f) * tsize_]; }
  const render::Renderer& renderer() const { return renderer_; }
  const TemplateParams& params() const { return p_; }

 private:
  const ArmModel* m_ = nullptr;
  TemplateParams p_;
  render::Renderer renderer_;
  render::Scene scene_;
  std::vector<render::TexturedRect> rects_;
  std::vector<FeatureView> views_;
  std::vector<float> templates_, masks_;
  std::size_t tsize_ = 0;
  Eigen::Isometry3d T_cam_world_ = Eigen::Isometry3d::Identity();
};

}  // namespace robot::articulated
