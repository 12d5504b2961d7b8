#include "estimation/render/procedural_texture.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace robot::render {

namespace {
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double lattice(std::uint64_t seed, int octave, int x, int y) {
  const std::uint64_t h = mix(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(octave) * 0x632BE59BD9B4E019ULL +
                              static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) * 0x85EBCA77C2B2AE63ULL +
                              static_cast<std::uint64_t>(static_cast<std::uint32_t>(y)) * 0xC2B2AE3D27D4EB4FULL);
  return static_cast<double>(h >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}
double smooth(double t) { return t * t * (3 - 2 * t); }
}  // namespace

Texture make_procedural_texture(const ProceduralTextureParams& p) {
  const int n = p.size_px;
  std::vector<double> acc(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  double amp = 1.0, norm = 0.0, period = p.base_period_px;
  for (int o = 0; o < p.octaves && period >= 1.5; ++o) {
    // Periodic lattice so the tile repeats seamlessly.
    const int cells = std::max(1, static_cast<int>(std::lround(n / period)));
    const double cell = static_cast<double>(n) / cells;
    for (int y = 0; y < n; ++y) {
      const double fy = y / cell;
      const int y0 = static_cast<int>(fy);
      const double ty = smooth(fy - y0);
      for (int x = 0; x < n; ++x) {
        const double fx = x / cell;
        const int x0 = static_cast<int>(fx);
        const double tx = smooth(fx - x0);
        const double a = lattice(p.seed, o, x0 % cells, y0 % cells), b = lattice(p.seed, o, (x0 + 1) % cells, y0 % cells);
        const double c = lattice(p.seed, o, x0 % cells, (y0 + 1) % cells), d = lattice(p.seed, o, (x0 + 1) % cells, (y0 + 1) % cells);
        acc[static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)] +=
            amp * ((a + tx * (b - a)) + ty * ((c + tx * (d - c)) - (a + tx * (b - a))));
      }
    }
    norm += amp;
    amp *= p.persistence;
    period *= 0.5;
  }
  for (double& v : acc) v = p.mean + p.contrast * (v / std::max(norm, 1e-9)) * 1.8;

  std::uint64_t s = mix(p.seed ^ 0x5BD1E995ULL);
  auto rnd = [&]() { s = mix(s + 0x9E3779B97F4A7C15ULL); return static_cast<double>(s >> 11) * 0x1.0p-53; };
  for (int k = 0; k < p.speckles; ++k) {
    const double cx = rnd() * n, cy = rnd() * n, r = p.speckle_radius_px * (0.5 + rnd());
    const double val = rnd() < 0.5 ? p.mean - 2.2 * p.contrast : p.mean + 2.2 * p.contrast;
    for (int dy = -static_cast<int>(r) - 1; dy <= static_cast<int>(r) + 1; ++dy)
      for (int dx = -static_cast<int>(r) - 1; dx <= static_cast<int>(r) + 1; ++dx) {
        const double d2 = dx * dx + dy * dy;
        if (d2 > r * r) continue;
        const int x = ((static_cast<int>(cx) + dx) % n + n) % n, y = ((static_cast<int>(cy) + dy) % n + n) % n;
        double& v = acc[static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)];
        v = 0.3 * v + 0.7 * val;
      }
  }
  for (int k = 0; k < p.stripes; ++k) {
    const bool horizontal = rnd() < 0.5;
    const int at = static_cast<int>(rnd() * n), w = 1 + static_cast<int>(rnd() * 3);
    for (int i = 0; i < n; ++i)
      for (int j = at; j < at + w; ++j) {
        const int x = horizontal ? i : j % n, y = horizontal ? j % n : i;
        acc[static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)] *= 0.45;
      }
  }
  std::vector<std::uint8_t> px(acc.size());
  for (std::size_t i = 0; i < acc.size(); ++i) px[i] = static_cast<std::uint8_t>(std::clamp(acc[i] * 255.0 + 0.5, 0.0, 255.0));
  return Texture(n, n, std::move(px), /*repeat=*/true);
}

}  // namespace robot::render
