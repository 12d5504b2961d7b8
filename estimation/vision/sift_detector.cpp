#include "estimation/vision/sift_detector.hpp"

#include <algorithm>
#include <cmath>

namespace robot::vision {

namespace {
constexpr int kBorder = 5;
constexpr int kMaxRefineSteps = 5;
constexpr int kOriBins = 36;
constexpr float kOriPeakRatio = 0.8F;
constexpr float kOriSigmaFactor = 1.5F;
constexpr float kOriRadiusFactor = 3.0F * kOriSigmaFactor;
constexpr int kDescWidth = 4;
constexpr int kDescBins = 8;
constexpr float kDescScale = 3.0F;
constexpr float kDescClamp = 0.2F;
constexpr float kPi = 3.14159265358979F;

int index(int o, int i, int per_octave) { return o * per_octave + i; }

// atan2 to within 0.0015 rad (a third-order minimax fit on [0, 1] folded into every octant),
// several times faster than the library's: orientations go into 10 and 45 degree bins.
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0F) return 0.0F;
  const float a = mn / mx;
  const float s = a * a;
  float r = ((-0.0464964749F * s + 0.15931422F) * s - 0.327622764F) * s * a + a;
  if (ay > ax) r = 1.57079637F - r;
  if (x < 0) r = 3.14159274F - r;
  return y < 0 ? -r : r;
}
}  // namespace

void SiftDetector::configure(int width, int height, const SiftParams& p) {
  p_ = p;
  width_ = width;
  height_ = height;
  octaves_ = p.octaves;
  if (octaves_ <= 0) {
    octaves_ = 1;
    while (octaves_ < 5 && (std::min(width, height) >> octaves_) >= 16) ++octaves_;
  }
  const int s = p.scales_per_octave;
  gauss_.assign(static_cast<std::size_t>(octaves_ * (s + 3)), {});
  dog_.assign(static_cast<std::size_t>(octaves_ * (s + 2)), {});
  for (int o = 0; o < octaves_; ++o) {
    const int w = width >> o, h = height >> o;
    for (int i = 0; i < s + 3; ++i) gauss_[static_cast<std::size_t>(index(o, i, s + 3))].resize(w, h);
    for (int i = 0; i < s + 2; ++i) dog_[static_cast<std::size_t>(index(o, i, s + 2))].resize(w, h);
  }
  base_.resize(width, height);
  base_blur_.configure(std::sqrt(std::max(0.01, p.sigma * p.sigma - p.input_sigma * p.input_sigma)), width, height);
  // Level i has total blur sigma k^i; each level blurs the previous one by the difference.
  level_blur_.assign(static_cast<std::size_t>(s + 3), {});
  const double k = std::pow(2.0, 1.0 / s);
  for (int i = 1; i < s + 3; ++i) {
    const double prev = p.sigma * std::pow(k, i - 1), total = prev * k;
    level_blur_[static_cast<std::size_t>(i)].configure(std::sqrt(total * total - prev * prev), width, height);
  }
  candidates_.assign(static_cast<std::size_t>(std::max(64, p.max_features * 8)), {});
  features_.assign(static_cast<std::size_t>(p.max_features * std::max(1, p.max_orientations)), {});
  hist_.assign(static_cast<std::size_t>((kDescWidth + 2) * (kDescWidth + 2) * (kDescBins + 2)), 0.0F);
}

void SiftDetector::build_pyramid(const ImageF32& image) noexcept {
  const int s = p_.scales_per_octave;
  for (int o = 0; o < octaves_; ++o) {
    ImageF32& g0 = gauss_[static_cast<std::size_t>(index(o, 0, s + 3))];
    if (o == 0) {
      base_blur_.apply(image, g0);
    } else {
      // Level s of the previous octave has twice the base blur: every second pixel of it.
      const ImageF32& src = gauss_[static_cast<std::size_t>(index(o - 1, s, s + 3))];
      for (int y = 0; y < g0.height; ++y) {
        const float* r = src.row(2 * y);
        float* d = g0.row(y);
        for (int x = 0; x < g0.width; ++x) d[x] = r[2 * x];
      }
    }
    for (int i = 1; i < s + 3; ++i)
      level_blur_[static_cast<std::size_t>(i)].apply(gauss_[static_cast<std::size_t>(index(o, i - 1, s + 3))],
                                                     gauss_[static_cast<std::size_t>(index(o, i, s + 3))]);
    for (int i = 0; i < s + 2; ++i) {
      const ImageF32& a = gauss_[static_cast<std::size_t>(index(o, i, s + 3))];
      const ImageF32& b = gauss_[static_cast<std::size_t>(index(o, i + 1, s + 3))];
      ImageF32& d = dog_[static_cast<std::size_t>(index(o, i, s + 2))];
      const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
      for (std::size_t j = 0; j < n; ++j) d.pixels[j] = b.pixels[j] - a.pixels[j];
    }
  }
}

bool SiftDetector::refine(int o, int& layer, int& x, int& y, Candidate& c) const noexcept {
  const int s = p_.scales_per_octave;
  float xs = 0, xr = 0, xc = 0;  // offsets in scale, row, column
  float dx = 0, dy = 0, ds = 0, v = 0;
  int step = 0;
  for (; step < kMaxRefineSteps; ++step) {
    const ImageF32& prev = dog_[static_cast<std::size_t>(index(o, layer - 1, s + 2))];
    const ImageF32& cur = dog_[static_cast<std::size_t>(index(o, layer, s + 2))];
    const ImageF32& next = dog_[static_cast<std::size_t>(index(o, layer + 1, s + 2))];
    v = cur.at(x, y);
    dx = 0.5F * (cur.at(x + 1, y) - cur.at(x - 1, y));
    dy = 0.5F * (cur.at(x, y + 1) - cur.at(x, y - 1));
    ds = 0.5F * (next.at(x, y) - prev.at(x, y));
    const float dxx = cur.at(x + 1, y) + cur.at(x - 1, y) - 2 * v;
    const float dyy = cur.at(x, y + 1) + cur.at(x, y - 1) - 2 * v;
    const float dss = next.at(x, y) + prev.at(x, y) - 2 * v;
    const float dxy = 0.25F * (cur.at(x + 1, y + 1) - cur.at(x - 1, y + 1) - cur.at(x + 1, y - 1) + cur.at(x - 1, y - 1));
    const float dxs = 0.25F * (next.at(x + 1, y) - next.at(x - 1, y) - prev.at(x + 1, y) + prev.at(x - 1, y));
    const float dys = 0.25F * (next.at(x, y + 1) - next.at(x, y - 1) - prev.at(x, y + 1) + prev.at(x, y - 1));
    // Solve H * X = -g by Cramer's rule (3 x 3, symmetric).
    const double a = dxx, b = dxy, cc = dxs, d = dyy, e = dys, f = dss;
    const double det = a * (d * f - e * e) - b * (b * f - e * cc) + cc * (b * e - d * cc);
    if (std::abs(det) < 1e-12) return false;
    const double g0 = -dx, g1 = -dy, g2 = -ds;
    xc = static_cast<float>((g0 * (d * f - e * e) - b * (g1 * f - e * g2) + cc * (g1 * e - d * g2)) / det);
    xr = static_cast<float>((a * (g1 * f - e * g2) - g0 * (b * f - e * cc) + cc * (b * g2 - g1 * cc)) / det);
    xs = static_cast<float>((a * (d * g2 - g1 * e) - b * (b * g2 - g1 * cc) + g0 * (b * e - d * cc)) / det);
    if (std::abs(xc) < 0.5F && std::abs(xr) < 0.5F && std::abs(xs) < 0.5F) break;
    if (std::abs(xc) > 1e4F || std::abs(xr) > 1e4F || std::abs(xs) > 1e4F) return false;
    x += static_cast<int>(std::lround(xc));
    y += static_cast<int>(std::lround(xr));
    layer += static_cast<int>(std::lround(xs));
    if (layer < 1 || layer > s || x < kBorder || x >= cur.width - kBorder || y < kBorder || y >= cur.height - kBorder) return false;
  }
  if (step >= kMaxRefineSteps) return false;
  const float contrast = v + 0.5F * (dx * xc + dy * xr + ds * xs);
  if (std::abs(contrast) * static_cast<float>(s) < static_cast<float>(p_.contrast_threshold)) return false;
  // Edge response: principal curvature ratio from the 2 x 2 spatial Hessian.
  const ImageF32& cur = dog_[static_cast<std::size_t>(index(o, layer, s + 2))];
  const float vv = cur.at(x, y);
  const float dxx = cur.at(x + 1, y) + cur.at(x - 1, y) - 2 * vv;
  const float dyy = cur.at(x, y + 1) + cur.at(x, y - 1) - 2 * vv;
  const float dxy = 0.25F * (cur.at(x + 1, y + 1) - cur.at(x - 1, y + 1) - cur.at(x + 1, y - 1) + cur.at(x - 1, y - 1));
  const float tr = dxx + dyy, det = dxx * dyy - dxy * dxy;
  const float r = static_cast<float>(p_.edge_ratio);
  if (det <= 0 || tr * tr * r >= (r + 1) * (r + 1) * det) return false;
  c.x = static_cast<float>(x) + xc;
  c.y = static_cast<float>(y) + xr;
  c.scale_sigma = static_cast<float>(p_.sigma * std::pow(2.0, (layer + xs) / s));
  c.response = std::abs(contrast);
  c.octave = static_cast<std::int16_t>(o);
  c.layer = static_cast<std::int16_t>(layer);
  return true;
}

void SiftDetector::find_extrema(int o) noexcept {
  const int s = p_.scales_per_octave;
  const float prefilter = static_cast<float>(0.5 * p_.contrast_threshold / s);
  for (int i = 1; i <= s; ++i) {
    const ImageF32& prev = dog_[static_cast<std::size_t>(index(o, i - 1, s + 2))];
    const ImageF32& cur = dog_[static_cast<std::size_t>(index(o, i, s + 2))];
    const ImageF32& next = dog_[static_cast<std::size_t>(index(o, i + 1, s + 2))];
    for (int y = kBorder; y < cur.height - kBorder; ++y) {
      for (int x = kBorder; x < cur.width - kBorder; ++x) {
        const float v = cur.at(x, y);
        if (std::abs(v) <= prefilter) continue;
        bool is_max = v > 0, is_min = v < 0;
        for (int dy = -1; dy <= 1 && (is_max || is_min); ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const float a = prev.at(x + dx, y + dy), b = next.at(x + dx, y + dy), m = cur.at(x + dx, y + dy);
            if (is_max && (a > v || b > v || ((dx || dy) && m >= v))) is_max = false;
            if (is_min && (a < v || b < v || ((dx || dy) && m <= v))) is_min = false;
          }
        }
        if (!is_max && !is_min) continue;
        ++extrema_found_;
        int layer = i, xx = x, yy = y;
        Candidate c{};
        if (!refine(o, layer, xx, yy, c)) continue;
        if (n_candidates_ < candidates_.size()) {
          candidates_[n_candidates_++] = c;
        } else {
          // Full: replace the weakest (rare; capacity is several times max_features).
          auto weakest = std::min_element(candidates_.begin(), candidates_.end(),
                                          [](const Candidate& a, const Candidate& b) { return a.response < b.response; });
          if (weakest->response < c.response) *weakest = c;
        }
      }
    }
  }
}

int SiftDetector::orientations(const Candidate& c, float* angles) const noexcept {
  const int s = p_.scales_per_octave;
  const ImageF32& g = gauss_[static_cast<std::size_t>(index(c.octave, c.layer, s + 3))];
  float hist[kOriBins + 4] = {};
  float* h = hist + 2;
  const float sigma = kOriSigmaFactor * c.scale_sigma;
  const int radius = static_cast<int>(std::lround(kOriRadiusFactor * c.scale_sigma));
  const int cx = static_cast<int>(std::lround(c.x)), cy = static_cast<int>(std::lround(c.y));
  const float wscale = -1.0F / (2.0F * sigma * sigma);
  for (int dy = -radius; dy <= radius; ++dy) {
    const int y = cy + dy;
    if (y <= 0 || y >= g.height - 1) continue;
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = cx + dx;
      if (x <= 0 || x >= g.width - 1) continue;
      const float gx = g.at(x + 1, y) - g.at(x - 1, y);
      const float gy = g.at(x, y - 1) - g.at(x, y + 1);
      const float w = std::exp(static_cast<float>(dx * dx + dy * dy) * wscale);
      const float ang = fast_atan2(gy, gx);
      int bin = static_cast<int>(std::lround(kOriBins * (ang + kPi) / (2 * kPi)));
      bin = (bin % kOriBins + kOriBins) % kOriBins;
      h[bin] += w * std::sqrt(gx * gx + gy * gy);
    }
  }
  // Smooth circularly with [1 4 6 4 1] / 16.
  float sm[kOriBins];
  for (int i = 0; i < kOriBins; ++i) {
    auto at = [&](int j) { return h[(j % kOriBins + kOriBins) % kOriBins]; };
    sm[i] = (at(i - 2) + at(i + 2)) * (1.0F / 16) + (at(i - 1) + at(i + 1)) * (4.0F / 16) + at(i) * (6.0F / 16);
  }
  const float peak = *std::max_element(sm, sm + kOriBins);
  int n = 0;
  for (int i = 0; i < kOriBins && n < p_.max_orientations; ++i) {
    const float l = sm[(i + kOriBins - 1) % kOriBins], r = sm[(i + 1) % kOriBins];
    if (sm[i] > l && sm[i] > r && sm[i] >= kOriPeakRatio * peak) {
      const float off = 0.5F * (l - r) / (l - 2 * sm[i] + r);
      float bin = static_cast<float>(i) + off;
      angles[n++] = bin * (2 * kPi / kOriBins) - kPi;
    }
  }
  return n;
}

void SiftDetector::describe(const Candidate& c, float angle, SiftFeature& f) noexcept {
  const int s = p_.scales_per_octave;
  const ImageF32& g = gauss_[static_cast<std::size_t>(index(c.octave, c.layer, s + 3))];
  const float cos_t = std::cos(angle), sin_t = std::sin(angle);
  const float hist_width = kDescScale * c.scale_sigma;
  const int radius = static_cast<int>(std::lround(hist_width * 1.4142135F * (kDescWidth + 1) * 0.5F));
  const float wscale = -1.0F / (kDescWidth * kDescWidth * 0.5F);
  float* hist = hist_.data();
  std::fill(hist, hist + hist_.size(), 0.0F);
  const int cx = static_cast<int>(std::lround(c.x)), cy = static_cast<int>(std::lround(c.y));
  auto hidx = [](int r, int cc, int o) { return (r * (kDescWidth + 2) + cc) * (kDescBins + 2) + o; };
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      // Sample position in the rotated descriptor frame, in units of histogram cells.
      // Angles are measured with y up (gradients too), pixel rows run down: hence these signs.
      const float c_rot = (static_cast<float>(dx) * cos_t - static_cast<float>(dy) * sin_t) / hist_width;
      const float r_rot = (static_cast<float>(dx) * sin_t + static_cast<float>(dy) * cos_t) / hist_width;
      const float rbin = r_rot + kDescWidth / 2.0F - 0.5F, cbin = c_rot + kDescWidth / 2.0F - 0.5F;
      if (rbin <= -1 || rbin >= kDescWidth || cbin <= -1 || cbin >= kDescWidth) continue;
      const int x = cx + dx, y = cy + dy;
      if (x <= 0 || x >= g.width - 1 || y <= 0 || y >= g.height - 1) continue;
      const float gx = g.at(x + 1, y) - g.at(x - 1, y);
      const float gy = g.at(x, y - 1) - g.at(x, y + 1);
      float ori = fast_atan2(gy, gx) - angle;
      while (ori < 0) ori += 2 * kPi;
      while (ori >= 2 * kPi) ori -= 2 * kPi;
      const float obin = ori * (kDescBins / (2 * kPi));
      const float mag = std::sqrt(gx * gx + gy * gy) * std::exp((c_rot * c_rot + r_rot * r_rot) * wscale);
      const int r0 = static_cast<int>(std::floor(rbin)), c0 = static_cast<int>(std::floor(cbin));
      int o0 = static_cast<int>(std::floor(obin));
      const float fr = rbin - static_cast<float>(r0), fc = cbin - static_cast<float>(c0), fo = obin - static_cast<float>(o0);
      if (o0 >= kDescBins) o0 -= kDescBins;
      // Trilinear: the sample spreads over two cells in each of row, column and orientation.
      for (int ir = 0; ir < 2; ++ir) {
        const float wr = ir ? fr : 1 - fr;
        for (int ic = 0; ic < 2; ++ic) {
          const float wc = ic ? fc : 1 - fc;
          for (int io = 0; io < 2; ++io) {
            const float wo = io ? fo : 1 - fo;
            hist[hidx(r0 + ir + 1, c0 + ic + 1, o0 + io)] += mag * wr * wc * wo;
          }
        }
      }
    }
  }
  // Fold the wrapped orientation bin back and drop the padding cells.
  float norm2 = 0;
  for (int r = 0; r < kDescWidth; ++r) {
    for (int cc = 0; cc < kDescWidth; ++cc) {
      float* cell = hist + hidx(r + 1, cc + 1, 0);
      cell[0] += cell[kDescBins];
      cell[1] += cell[kDescBins + 1];
      for (int o = 0; o < kDescBins; ++o) {
        const float v = cell[o];
        f.descriptor[static_cast<std::size_t>((r * kDescWidth + cc) * kDescBins + o)] = v;
        norm2 += v * v;
      }
    }
  }
  const float clamp = kDescClamp * std::sqrt(norm2);
  norm2 = 0;
  for (float& v : f.descriptor) {
    v = std::min(v, clamp);
    norm2 += v * v;
  }
  const float inv = norm2 > 0 ? 1.0F / std::sqrt(norm2) : 0.0F;
  for (float& v : f.descriptor) v *= inv;
  const float scale = static_cast<float>(1 << c.octave);
  f.x = c.x * scale;
  f.y = c.y * scale;
  f.size = c.scale_sigma * scale;
  f.angle_rad = angle;
  f.response = c.response;
  f.octave = c.octave;
}

std::span<const SiftFeature> SiftDetector::detect(const ImageF32& image) noexcept {
  n_candidates_ = 0;
  n_features_ = 0;
  extrema_found_ = 0;
  if (image.width != width_ || image.height != height_) return {};
  build_pyramid(image);
  for (int o = 0; o < octaves_; ++o) find_extrema(o);
  const std::size_t keep = std::min(n_candidates_, static_cast<std::size_t>(p_.max_features));
  auto stronger = [](const Candidate& a, const Candidate& b) { return a.response > b.response; };
  std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep),
                    candidates_.begin() + static_cast<std::ptrdiff_t>(n_candidates_), stronger);
  for (std::size_t i = 0; i < keep; ++i) {
    float angles[8];
    const int n = orientations(candidates_[i], angles);
    for (int a = 0; a < n && n_features_ < features_.size(); ++a) describe(candidates_[i], angles[a], features_[n_features_++]);
  }
  return {features_.data(), n_features_};
}

}  // namespace robot::vision
