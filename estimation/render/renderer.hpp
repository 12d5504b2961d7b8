#pragma once
// Z-buffered rasteriser for textured rectangles, seen through a CameraModel. Each rectangle is
// filled span by span on an ideal pinhole canvas with exact perspective (one division per pixel,
// from the ray-plane intersection) and trilinear mip-mapped texture sampling; the canvas is then
// remapped through the lens distortion with a lookup table built once. Outputs per pixel: shaded
// albedo, z depth, range, incidence cosine and object id. All buffers are allocated in configure().
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/render/camera_model.hpp"
#include "estimation/render/scene.hpp"

namespace robot::render {

struct RenderStats {
  int rects_drawn = 0;
  int rects_culled = 0;
  std::int64_t pixels_shaded = 0;
};

class Renderer {
 public:
  // Allocates every buffer; max_rects bounds static + dynamic rectangles per frame.
  void configure(const CameraIntrinsics& k, std::size_t max_rects = 4096);

  // Which per-pixel outputs besides albedo the last render remaps to the output image (all by
  // default); a grey camera needs none of them and saves their cost.
  void set_outputs(bool depth, bool incidence, bool object_ids) {
    want_depth_ = depth;
    want_cos_ = incidence;
    want_id_ = object_ids;
  }

  // Renders the scene seen from T_world_cam (camera optical frame: z forward, x right, y down).
  // Returns false if more than max_rects rectangles were given (the frame is still drawn, truncated).
  bool render(const Scene& scene, std::span<const TexturedRect> dynamic, const Eigen::Isometry3d& T_world_cam);

  // Grey image from the last render: clamp(gain * albedo * 255 + offset + N(0, noise_std)), 8-bit.
  // noise_seed picks the noise pattern (same seed, same noise: deterministic simulation).
  void to_grey(std::uint8_t* out, int stride_bytes, float gain, float offset, float noise_std,
               std::uint64_t noise_seed) const;
  // The same from a caller's albedo image (width*height), e.g. several renders averaged over the
  // exposure for motion blur.
  void to_grey(const float* albedo, std::uint8_t* out, int stride_bytes, float gain, float offset, float noise_std,
               std::uint64_t noise_seed) const;

  const CameraModel& camera() const { return camera_; }
  int width() const { return k_.width; }
  int height() const { return k_.height; }
  // Output-resolution buffers of the last render (row-major, width*height).
  const std::vector<float>& albedo() const { return out_albedo_; }
  const std::vector<float>& depth_z_m() const { return out_z_; }         // +inf where nothing was hit
  const std::vector<float>& cos_incidence() const { return out_cos_; }
  const std::vector<std::uint32_t>& object_id() const { return out_id_; }
  const RenderStats& stats() const { return stats_; }

 private:
  void draw_rect(const Scene& scene, const TexturedRect& r, const Eigen::Isometry3d& T_cam_world);
  void finish_background(float background);
  void remap();

  CameraIntrinsics k_;
  CameraModel camera_;
  int margin_ = 0, iw_ = 0, ih_ = 0;  // ideal canvas
  double icx_ = 0, icy_ = 0;
  std::vector<float> albedo_, acc_, z_, cos_;  // acc_: coverage composited so far (0..1)
  std::vector<float> ray_norm_;                // |(x, y, 1)| of each canvas pixel's ray
  std::vector<std::uint32_t> id_;
  std::vector<float> out_albedo_, out_z_, out_cos_;
  std::vector<std::uint32_t> out_id_;
  struct MapEntry {
    std::int32_t index;  // top-left ideal pixel, -1 if outside
    float ax, ay;        // bilinear weights
  };
  std::vector<MapEntry> map_;
  std::vector<std::pair<float, const TexturedRect*>> order_;
  std::vector<float> noise_;
  std::size_t max_rects_ = 0;
  RenderStats stats_;
  bool want_depth_ = true, want_cos_ = true, want_id_ = true;
};

}  // namespace robot::render
