#include "estimation/vision/fast_detector.hpp"

#include <algorithm>
#include <cstdlib>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace robot::vision {

namespace {
// Bresenham circle of radius 3, clockwise from the top.
constexpr int kCircle[16][2] = {{0, -3}, {1, -3}, {2, -2}, {3, -1}, {3, 0}, {3, 1}, {2, 2}, {1, 3},
                                {0, 3}, {-1, 3}, {-2, 2}, {-3, 1}, {-3, 0}, {-3, -1}, {-2, -2}, {-1, -3}};

// Score of a FAST-9 corner at p (0 if none).
int fast9_score(const std::uint8_t* p, const int* off, int t) {
  const int c = p[0];
  // Quick rejection: any 9-arc of the 16 spans two neighbouring compass points (0-4, 4-8, 8-12,
  // 12-0), so two neighbours must be brighter, or two darker, than the centre by more than t.
  const int a0 = p[off[0]], a4 = p[off[4]], a8 = p[off[8]], a12 = p[off[12]];
  const int hi = c + t, lo = c - t;
  const unsigned bright = (a0 > hi ? 1U : 0U) | (a4 > hi ? 2U : 0U) | (a8 > hi ? 4U : 0U) | (a12 > hi ? 8U : 0U);
  const unsigned dark = (a0 < lo ? 1U : 0U) | (a4 < lo ? 2U : 0U) | (a8 < lo ? 4U : 0U) | (a12 < lo ? 8U : 0U);
  auto adjacent = [](unsigned m) { return (m & ((m >> 1) | (m << 3))) & 15U; };
  if (!adjacent(bright) && !adjacent(dark)) return 0;
  int d[16];
  std::uint32_t mb = 0, md = 0;
  for (int i = 0; i < 16; ++i) {
    d[i] = static_cast<int>(p[off[i]]) - c;
    mb |= (d[i] > t ? 1U : 0U) << i;
    md |= (d[i] < -t ? 1U : 0U) << i;
  }
  // The segment test on bit masks (the circle doubled so a run may wrap): 9 contiguous set bits.
  auto has_run9 = [](std::uint32_t m) {
    m |= m << 16;
    std::uint32_t r = m & (m >> 1);
    r &= r >> 2;
    r &= r >> 4;
    r &= m >> 8;
    return r != 0;
  };
  if (!has_run9(mb) && !has_run9(md)) return 0;
  // Score (Rosten & Drummond's V): the larger of the sums of |d| - t over the brighter and over the
  // darker pixels, so the tip of a corner, with the most of them, beats the pixels beside it.
  int sb = 0, sd = 0;
  for (int i = 0; i < 16; ++i) {
    sb += d[i] > t ? d[i] - t : 0;
    sd += d[i] < -t ? -d[i] - t : 0;
  }
  const int best = std::max(has_run9(mb) ? sb : 0, has_run9(md) ? sd : 0);
  return best;
}
}  // namespace

void FastDetector::configure(int width, int height, const FastParams& p) {
  p_ = p;
  width_ = width;
  height_ = height;
  const int cells = p.grid_cols * p.grid_rows;
  per_cell_ = std::max(1, (p.max_corners + cells - 1) / cells);
  score_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  cand_.assign(static_cast<std::size_t>(width), 0);
  cell_best_.assign(static_cast<std::size_t>(cells * per_cell_), FastCorner{});
  cell_count_.assign(static_cast<std::size_t>(cells), 0);
  out_.reserve(static_cast<std::size_t>(cells * per_cell_));
}

std::span<const FastCorner> FastDetector::detect(const std::uint8_t* img, int stride) {
  int off[16];
  for (int i = 0; i < 16; ++i) off[i] = kCircle[i][0] + kCircle[i][1] * stride;
  const int b = std::max(3, p_.border_px);
  std::fill(score_.begin(), score_.end(), 0);
  for (int y = b; y < height_ - b; ++y) {
    const std::uint8_t* row = img + static_cast<std::ptrdiff_t>(y) * stride;
    const std::uint8_t* up = row - 3 * stride;
    const std::uint8_t* down = row + 3 * stride;
    std::int16_t* srow = score_.data() + static_cast<std::ptrdiff_t>(y) * width_;
    // The compass test for the whole row first, branch-free so that it vectorises; the full test
    // and the score only where it passes.
    std::uint8_t* cand = cand_.data();
    const int t = p_.threshold;
    int x0 = b;
#if defined(__SSE2__)
    // Sixteen pixels at a time (SSE2, every x86-64): with saturating arithmetic, a > c + t is
    // subs(a, min(c + t, 255)) != 0 and a < c - t is subs(max(c - t, 0), a) != 0, as the scalar
    // test below. A zero lane of z* means "brighter" (zb) or "darker" (zd) at that compass point;
    // a pixel fails when no two neighbouring points are both, and is scored where it passes.
    if (t >= 0 && t <= 255) {
      const __m128i vt = _mm_set1_epi8(static_cast<char>(t)), zero = _mm_setzero_si128();
      auto load = [](const std::uint8_t* q) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(q)); };
      for (; x0 + 16 <= width_ - b; x0 += 16) {
        const __m128i c = load(row + x0);
        const __m128i hi = _mm_adds_epu8(c, vt), lo = _mm_subs_epu8(c, vt);
        const __m128i a0 = load(up + x0), a4 = load(row + x0 + 3), a8 = load(down + x0), a12 = load(row + x0 - 3);
        const __m128i zb0 = _mm_cmpeq_epi8(_mm_subs_epu8(a0, hi), zero), zb4 = _mm_cmpeq_epi8(_mm_subs_epu8(a4, hi), zero);
        const __m128i zb8 = _mm_cmpeq_epi8(_mm_subs_epu8(a8, hi), zero), zb12 = _mm_cmpeq_epi8(_mm_subs_epu8(a12, hi), zero);
        const __m128i zd0 = _mm_cmpeq_epi8(_mm_subs_epu8(lo, a0), zero), zd4 = _mm_cmpeq_epi8(_mm_subs_epu8(lo, a4), zero);
        const __m128i zd8 = _mm_cmpeq_epi8(_mm_subs_epu8(lo, a8), zero), zd12 = _mm_cmpeq_epi8(_mm_subs_epu8(lo, a12), zero);
        const __m128i no_bright = _mm_and_si128(_mm_and_si128(_mm_or_si128(zb0, zb4), _mm_or_si128(zb4, zb8)),
                                                _mm_and_si128(_mm_or_si128(zb8, zb12), _mm_or_si128(zb12, zb0)));
        const __m128i no_dark = _mm_and_si128(_mm_and_si128(_mm_or_si128(zd0, zd4), _mm_or_si128(zd4, zd8)),
                                              _mm_and_si128(_mm_or_si128(zd8, zd12), _mm_or_si128(zd12, zd0)));
        auto pass = static_cast<unsigned>(_mm_movemask_epi8(_mm_and_si128(no_bright, no_dark))) ^ 0xFFFFU;
        while (pass) {
          const int x = x0 + __builtin_ctz(pass);
          pass &= pass - 1;
          srow[x] = static_cast<std::int16_t>(std::min(32767, fast9_score(row + x, off, t)));
        }
      }
    }
#endif
    for (int x = x0; x < width_ - b; ++x) {
      const int c = row[x], hi = c + t, lo = c - t;
      const int a0 = up[x], a4 = row[x + 3], a8 = down[x], a12 = row[x - 3];
      const unsigned bright = static_cast<unsigned>(a0 > hi) | static_cast<unsigned>(a4 > hi) << 1 |
                              static_cast<unsigned>(a8 > hi) << 2 | static_cast<unsigned>(a12 > hi) << 3;
      const unsigned dark = static_cast<unsigned>(a0 < lo) | static_cast<unsigned>(a4 < lo) << 1 |
                            static_cast<unsigned>(a8 < lo) << 2 | static_cast<unsigned>(a12 < lo) << 3;
      cand[x] = static_cast<std::uint8_t>(((bright & ((bright >> 1) | (bright << 3))) | (dark & ((dark >> 1) | (dark << 3)))) & 15U);
    }
    for (int x = x0; x < width_ - b; ++x)
      if (cand[x]) srow[x] = static_cast<std::int16_t>(std::min(32767, fast9_score(row + x, off, t)));
  }
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  const int cw = (width_ + p_.grid_cols - 1) / p_.grid_cols, ch = (height_ + p_.grid_rows - 1) / p_.grid_rows;
  for (int y = b; y < height_ - b; ++y) {
    const std::int16_t* s = score_.data() + static_cast<std::ptrdiff_t>(y) * width_;
    for (int x = b; x < width_ - b; ++x) {
#if defined(__SSE2__)
      // Most pixels are no corner: eight zero scores skipped at once.
      if (x + 8 <= width_ - b &&
          _mm_movemask_epi8(_mm_cmpeq_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + x)), _mm_setzero_si128())) == 0xFFFF) {
        x += 7;
        continue;
      }
#endif
      const int v = s[x];
      if (v == 0) continue;
      // 3x3 non-maximum suppression (ties broken by position so exactly one survives).
      if (v < s[x - 1] || v <= s[x + 1] || v < s[x - width_ - 1] || v < s[x - width_] || v < s[x - width_ + 1] ||
          v <= s[x + width_ - 1] || v <= s[x + width_] || v <= s[x + width_ + 1])
        continue;
      const int cell = (y / ch) * p_.grid_cols + (x / cw);
      FastCorner* best = cell_best_.data() + static_cast<std::ptrdiff_t>(cell) * per_cell_;
      std::int32_t& n = cell_count_[static_cast<std::size_t>(cell)];
      if (n == per_cell_ && v <= best[n - 1].score) continue;
      // Insertion into the cell's short sorted list.
      int i = n < per_cell_ ? n++ : n - 1;
      while (i > 0 && best[i - 1].score < v) {
        best[i] = best[i - 1];
        --i;
      }
      best[i] = {static_cast<std::int16_t>(x), static_cast<std::int16_t>(y), static_cast<std::int16_t>(v)};
    }
  }
  out_.clear();
  // Round-robin over the cells, strongest first in each, so the cap cuts evenly across the view.
  for (int rank = 0; rank < per_cell_; ++rank)
    for (std::size_t c = 0; c < cell_count_.size(); ++c)
      if (rank < cell_count_[c] && static_cast<int>(out_.size()) < p_.max_corners)
        out_.push_back(cell_best_[c * static_cast<std::size_t>(per_cell_) + static_cast<std::size_t>(rank)]);
  return {out_.data(), out_.size()};
}

}  // namespace robot::vision
