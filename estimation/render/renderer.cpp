#include "estimation/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace robot::render {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kNear = 0.02;  // m; surfaces closer than this are clipped

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// log2 to about 0.01: the exponent bits plus a quadratic fit of the mantissa (mip selection only).
inline float fast_log2(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const float e = static_cast<float>(static_cast<int>((bits >> 23) & 0xFF) - 127);
  bits = (bits & 0x007FFFFF) | 0x3F800000;
  float m;
  std::memcpy(&m, &bits, sizeof m);  // mantissa in [1, 2)
  return e + (-0.34484843F * m + 2.02466578F) * m - 0.67487759F;
}

// Fixed light direction for a little face shading (surfaces facing up and to one side are lighter).
const Eigen::Vector3d kLight = Eigen::Vector3d(0.3, 0.5, 0.81).normalized();
}  // namespace

void Renderer::configure(const CameraIntrinsics& k, std::size_t max_rects) {
  k_ = k;
  camera_ = CameraModel(k);
  max_rects_ = max_rects;
  // Margin: how far beyond the image the undistorted border reaches, so the canvas covers it.
  double extent = 0;
  if (k.has_distortion()) {
    for (int i = 0; i <= 200; ++i) {
      const double s = i / 200.0;
      const Eigen::Vector2d border[4] = {{s * (k.width - 1), 0}, {s * (k.width - 1), k.height - 1.0},
                                         {0, s * (k.height - 1)}, {k.width - 1.0, s * (k.height - 1)}};
      for (const auto& b : border) {
        const Eigen::Vector3d r = camera_.ray(b);
        const double x = k.fx * r.x() + k.cx, y = k.fy * r.y() + k.cy;
        extent = std::max({extent, -x, -y, x - (k.width - 1), y - (k.height - 1)});
      }
    }
  }
  margin_ = static_cast<int>(std::ceil(extent)) + 2;
  if (!k.has_distortion()) margin_ = 0;
  iw_ = k.width + 2 * margin_;
  ih_ = k.height + 2 * margin_;
  icx_ = k.cx + margin_;
  icy_ = k.cy + margin_;
  const std::size_t ideal = static_cast<std::size_t>(iw_) * static_cast<std::size_t>(ih_);
  const std::size_t out = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  albedo_.assign(ideal, 0.0F);
  acc_.assign(ideal, 0.0F);
  ray_norm_.resize(ideal);
  for (int y = 0; y < ih_; ++y)
    for (int x = 0; x < iw_; ++x) {
      const double dx = (x - icx_) / k.fx, dy = (y - icy_) / k.fy;
      ray_norm_[static_cast<std::size_t>(y) * static_cast<std::size_t>(iw_) + static_cast<std::size_t>(x)] =
          static_cast<float>(std::sqrt(dx * dx + dy * dy + 1.0));
    }
  z_.assign(ideal, kInf);
  cos_.assign(ideal, 0.0F);
  id_.assign(ideal, 0);
  out_albedo_.assign(out, 0.0F);
  out_z_.assign(out, kInf);
  out_cos_.assign(out, 0.0F);
  out_id_.assign(out, 0);
  map_.assign(k.has_distortion() ? out : 0, MapEntry{-1, 0, 0});
  if (k.has_distortion()) {
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x) {
        const Eigen::Vector3d r = camera_.ray({static_cast<double>(x), static_cast<double>(y)});
        const double ix = k.fx * r.x() + icx_, iy = k.fy * r.y() + icy_;
        const int x0 = static_cast<int>(std::floor(ix)), y0 = static_cast<int>(std::floor(iy));
        MapEntry& e = map_[static_cast<std::size_t>(y) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(x)];
        if (x0 < 0 || y0 < 0 || x0 + 1 >= iw_ || y0 + 1 >= ih_) continue;
        e.index = y0 * iw_ + x0;
        e.ax = static_cast<float>(ix - x0);
        e.ay = static_cast<float>(iy - y0);
      }
  }
  order_.clear();
  order_.reserve(max_rects);
  noise_.resize(1 << 19);  // longer than the largest image, so the pattern never repeats within a frame
  std::uint64_t s = 0x1234567ULL;
  for (std::size_t i = 0; i < noise_.size(); i += 2) {  // Box-Muller pairs
    s = mix(s + 0x9E3779B97F4A7C15ULL);
    const double u1 = (static_cast<double>(s >> 11) + 1.0) * 0x1.0p-53;
    s = mix(s + 0x9E3779B97F4A7C15ULL);
    const double u2 = static_cast<double>(s >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    noise_[i] = static_cast<float>(r * std::cos(2 * M_PI * u2));
    noise_[i + 1] = static_cast<float>(r * std::sin(2 * M_PI * u2));
  }
}

bool Renderer::render(const Scene& scene, std::span<const TexturedRect> dynamic, const Eigen::Isometry3d& T_world_cam) {
  stats_ = {};
  std::fill(albedo_.begin(), albedo_.end(), 0.0F);
  std::fill(acc_.begin(), acc_.end(), 0.0F);
  std::fill(z_.begin(), z_.end(), kInf);
  std::fill(cos_.begin(), cos_.end(), 0.0F);
  std::fill(id_.begin(), id_.end(), 0u);
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  const Eigen::Vector3d cam = T_world_cam.translation();

  // Front to back, so the depth test rejects hidden pixels before their texture is sampled.
  order_.clear();
  bool complete = true;
  auto enqueue = [&](const TexturedRect& r) {
    if (order_.size() >= max_rects_) {
      complete = false;
      return;
    }
    const Eigen::Vector3d centre = r.origin + 0.5 * (r.size_u_m * r.axis_u + r.size_v_m * r.axis_v);
    order_.emplace_back(static_cast<float>((centre - cam).squaredNorm()), &r);
  };
  for (const TexturedRect& r : scene.rects) enqueue(r);
  for (const TexturedRect& r : dynamic) enqueue(r);
  std::sort(order_.begin(), order_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [d2, r] : order_) draw_rect(scene, *r, T_cam_world);
  finish_background(scene.background_albedo);
  remap();
  return complete;
}

void Renderer::draw_rect(const Scene& scene, const TexturedRect& r, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d o = T * r.origin;
  const Eigen::Vector3d eu = T.linear() * r.axis_u, ev = T.linear() * r.axis_v;
  Eigen::Vector3d n = eu.cross(ev);
  // Back faces are drawn too (rectangles are two-sided), but a plane seen edge-on is skipped.
  if (std::abs(n.dot(o)) < 1e-9) {
    ++stats_.rects_culled;
    return;
  }
  // Clip the quad against the near plane (Sutherland-Hodgman), then project.
  Eigen::Vector3d in[4] = {o, o + r.size_u_m * eu, o + r.size_u_m * eu + r.size_v_m * ev, o + r.size_v_m * ev};
  Eigen::Vector3d poly[8];
  int np = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % 4];
    const bool ia = a.z() >= kNear, ib = b.z() >= kNear;
    if (ia) poly[np++] = a;
    if (ia != ib) poly[np++] = a + (b - a) * ((kNear - a.z()) / (b.z() - a.z()));
  }
  if (np < 3) {
    ++stats_.rects_culled;
    return;
  }
  double px[8], py[8], ymin = 1e30, ymax = -1e30, xmin = 1e30, xmax = -1e30;
  for (int i = 0; i < np; ++i) {
    px[i] = k_.fx * poly[i].x() / poly[i].z() + icx_;
    py[i] = k_.fy * poly[i].y() / poly[i].z() + icy_;
    ymin = std::min(ymin, py[i]);
    ymax = std::max(ymax, py[i]);
    xmin = std::min(xmin, px[i]);
    xmax = std::max(xmax, px[i]);
  }
  if (xmax < 0 || ymax < 0 || xmin > iw_ - 1 || ymin > ih_ - 1) {
    ++stats_.rects_culled;
    return;
  }
  ++stats_.rects_drawn;

  const Texture& tex = scene.textures[static_cast<std::size_t>(r.texture)];
  const float shade = static_cast<float>(0.6 + 0.4 * std::abs((r.axis_u.cross(r.axis_v)).dot(kLight))) * r.albedo_scale;
  // Ray through pixel (x, y): d = ((x - cx) / fx, (y - cy) / fy, 1). Everything below is linear in x, y.
  const double ifx = 1.0 / k_.fx, ify = 1.0 / k_.fy;
  const double nA = n.x() * ifx, nB = n.y() * ify, nC = n.z() - n.x() * icx_ * ifx - n.y() * icy_ * ify;
  const double num = n.dot(o);
  const double uA = eu.x() * ifx, uB = eu.y() * ify, uC = eu.z() - eu.x() * icx_ * ifx - eu.y() * icy_ * ify;
  const double vA = ev.x() * ifx, vB = ev.y() * ify, vC = ev.z() - ev.x() * icx_ * ifx - ev.y() * icy_ * ify;
  const double ou = o.dot(eu), ov = o.dot(ev);
  const double tpm = r.texels_per_m;
  const double n_norm = n.norm();
  const double lod_k = tpm / k_.fx;

  // Edge anti-aliasing: each pixel row is cut into kSubRows sub-rows; a pixel's coverage is the
  // mean horizontal overlap of those sub-row spans with the pixel. Partly covered pixels are
  // composited front to back (the rectangles are sorted near to far), so edges land with
  // sub-pixel accuracy instead of snapping to the pixel grid.
  constexpr int kSubRows = 8;
  const int y0 = std::max(0, static_cast<int>(std::floor(ymin + 0.5)));
  const int y1 = std::min(ih_ - 1, static_cast<int>(std::ceil(ymax - 0.5)));
  for (int y = y0; y <= y1; ++y) {
    double sl[kSubRows], sr[kSubRows];
    double lmin = 1e30, lmax = -1e30, rmin = 1e30, rmax = -1e30;
    int valid_rows = 0;
    for (int sub = 0; sub < kSubRows; ++sub) {
      const double ys = y - 0.5 + (sub + 0.5) / kSubRows;
      double left = 1e30, right = -1e30;
      for (int i = 0; i < np; ++i) {
        const int j = (i + 1) % np;
        const double ya = py[i], yb = py[j];
        if (ys < std::min(ya, yb) || ys > std::max(ya, yb) || ya == yb) continue;
        const double x = px[i] + (ys - ya) * (px[j] - px[i]) / (yb - ya);
        left = std::min(left, x);
        right = std::max(right, x);
      }
      sl[sub] = left;
      sr[sub] = right;
      if (left > right) {
        lmax = 1e30;  // a sub-row misses the polygon: no pixel in this row is fully covered
        rmin = -1e30;
        continue;
      }
      ++valid_rows;
      lmin = std::min(lmin, left);
      lmax = std::max(lmax, left);
      rmin = std::min(rmin, right);
      rmax = std::max(rmax, right);
    }
    if (valid_rows == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(lmin + 0.5)));
    const int x1 = std::min(iw_ - 1, static_cast<int>(std::ceil(rmax - 0.5)));
    const int full0 = static_cast<int>(std::ceil(lmax + 0.5)), full1 = static_cast<int>(std::floor(rmin - 0.5));
    const double yc = y;
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(iw_);
    // Everything per pixel is linear in x along the row: step it instead of recomputing. Single
    // precision is plenty here (sub-millimetre at 50 m) and twice as fast.
    const float fnA = static_cast<float>(nA), fuA = static_cast<float>(uA), fvA = static_cast<float>(vA);
    const float fnum = static_cast<float>(num), fou = static_cast<float>(ou), fov = static_cast<float>(ov);
    const float fsu = static_cast<float>(r.size_u_m), fsv = static_cast<float>(r.size_v_m);
    const float inv_n = static_cast<float>(1.0 / n_norm), flod_k = static_cast<float>(lod_k);
    const float ftpm = static_cast<float>(tpm), tou = static_cast<float>(r.texture_offset_u), tov = static_cast<float>(r.texture_offset_v);
    constexpr float kNearF = static_cast<float>(kNear);
    float denom = static_cast<float>(nA * x0 + nB * yc + nC);
    float uray = static_cast<float>(uA * x0 + uB * yc + uC);
    float vray = static_cast<float>(vA * x0 + vB * yc + vC);
    for (int x = x0; x <= x1; ++x, denom += fnA, uray += fuA, vray += fvA) {
      float cover = 1.0F;
      if (x < full0 || x > full1) {
        double c = 0;
        for (int sub = 0; sub < kSubRows; ++sub)
          c += std::max(0.0, std::min(sr[sub], x + 0.5) - std::max(sl[sub], x - 0.5));
        cover = static_cast<float>(c / kSubRows);
        if (cover <= 1e-4F) continue;
      }
      const std::size_t i = row + static_cast<std::size_t>(x);
      if (denom == 0.0F) continue;
      const float t = fnum / denom;  // z depth of the hit
      if (t < kNearF) continue;
      const bool nearer = t < z_[i];
      if (!nearer && acc_[i] >= 0.999F) continue;  // hidden behind a fully covering surface
      const float su = std::clamp(t * uray - fou, 0.0F, fsu);
      const float sv = std::clamp(t * vray - fov, 0.0F, fsv);
      const float dnorm = ray_norm_[i];
      const float cosi = std::abs(denom) * inv_n / dnorm;
      // Texels under one pixel: grows with distance and with grazing incidence.
      const float footprint = t * flod_k * dnorm / std::max(cosi, 0.05F);
      const float lod = footprint > 1.0F ? fast_log2(footprint) : 0.0F;
      const float a = shade * tex.sample(su * ftpm + tou, sv * ftpm + tov, lod);
      if (nearer) {
        // In front of what is there: this surface covers `cover` of the pixel, the rest shows through.
        albedo_[i] = cover * a + (1.0F - cover) * albedo_[i];
        acc_[i] = cover + (1.0F - cover) * acc_[i];
        if (cover >= 0.5F || !std::isfinite(z_[i])) {
          z_[i] = t;
          cos_[i] = cosi;
          id_[i] = r.object_id;
        }
      } else {
        // Behind a partly covering surface: fills what is left of the pixel.
        const float w = (1.0F - acc_[i]) * cover;
        albedo_[i] += w * a;
        acc_[i] += w;
      }
      ++stats_.pixels_shaded;
    }
  }
}

void Renderer::finish_background(float background) {
  for (std::size_t i = 0; i < albedo_.size(); ++i) albedo_[i] += (1.0F - acc_[i]) * background;
}

void Renderer::remap() {
  const std::size_t n = out_albedo_.size();
  if (map_.empty()) {  // no distortion: the canvas is the image
    std::copy(albedo_.begin(), albedo_.end(), out_albedo_.begin());
    if (want_depth_) std::copy(z_.begin(), z_.end(), out_z_.begin());
    if (want_cos_) std::copy(cos_.begin(), cos_.end(), out_cos_.begin());
    if (want_id_) std::copy(id_.begin(), id_.end(), out_id_.begin());
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const MapEntry& e = map_[i];
    if (e.index < 0) {
      out_albedo_[i] = 0;
      out_z_[i] = kInf;
      out_cos_[i] = 0;
      out_id_[i] = 0;
      continue;
    }
    const auto j = static_cast<std::size_t>(e.index);
    const std::size_t w = static_cast<std::size_t>(iw_);
    const float a = albedo_[j] + e.ax * (albedo_[j + 1] - albedo_[j]);
    const float b = albedo_[j + w] + e.ax * (albedo_[j + w + 1] - albedo_[j + w]);
    out_albedo_[i] = a + e.ay * (b - a);
    if (!(want_depth_ | want_cos_ | want_id_)) continue;
    const std::size_t nearest = j + (e.ax > 0.5F ? 1 : 0) + (e.ay > 0.5F ? w : 0);
    if (want_depth_) out_z_[i] = z_[nearest];
    if (want_cos_) out_cos_[i] = cos_[nearest];
    if (want_id_) out_id_[i] = id_[nearest];
  }
}

void Renderer::to_grey(std::uint8_t* out, int stride_bytes, float gain, float offset, float noise_std,
                       std::uint64_t noise_seed) const {
  to_grey(out_albedo_.data(), out, stride_bytes, gain, offset, noise_std, noise_seed);
}

void Renderer::to_grey(const float* albedo, std::uint8_t* out, int stride_bytes, float gain, float offset,
                       float noise_std, std::uint64_t noise_seed) const {
  // Each row reads a contiguous run of the noise table from its own seeded start, so the loop
  // vectorises and the pattern never repeats within a frame.
  const std::size_t span = noise_.size() - static_cast<std::size_t>(k_.width);
  const float scale = gain * 255.0F;
  for (int y = 0; y < k_.height; ++y) {
    std::uint8_t* row = out + static_cast<std::ptrdiff_t>(y) * stride_bytes;
    const float* a = albedo + static_cast<std::size_t>(y) * static_cast<std::size_t>(k_.width);
    const float* nz = noise_.data() + static_cast<std::size_t>(mix(noise_seed * 0x100000001B3ULL + static_cast<std::uint64_t>(y)) % span);
    const float sigma = noise_std;
    for (int x = 0; x < k_.width; ++x) {
      const float v = scale * a[x] + offset + sigma * nz[x] + 0.5F;
      row[x] = static_cast<std::uint8_t>(v < 0.0F ? 0.0F : (v > 255.0F ? 255.0F : v));
    }
  }
}

}  // namespace robot::render
