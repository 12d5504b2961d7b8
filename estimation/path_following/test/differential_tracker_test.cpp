// The differential tracker: a known warp (translation, scale 1.2, gain 0.7, bias 20) recovered to
// 0.05 px; tracks kept through an illumination change with the contrast model and lost without
// it; the stopping rules; no allocation in track().
#include <gtest/gtest.h>

#include <cmath>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/path_following/differential_tracker.hpp"
#include "estimation/path_following/test/synthetic_texture.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::path_following {
namespace {

constexpr int kW = 320, kH = 240;

ImagePyramid pyramid_of(const std::vector<std::uint8_t>& img, int levels = 4) {
  ImagePyramid p;
  p.configure(kW, kH, levels);
  p.build(img.data(), kW);
  return p;
}

TEST(DifferentialTracker, RecoversAKnownTranslationScaleAndContrast) {
  const test::SyntheticTexture tex(7);
  const auto ref_img = test::render(tex, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0);
  // The reference point (160, 120) appears at (166.3, 115.3); everything magnified by 1.2, gain 0.7, bias 20.
  const double rx = 160, ry = 120, tx = 6.3, ty = -4.7, scale = 1.2, gain = 0.7, bias = 20;
  const auto cur_img = test::render(tex, kW, kH, rx, ry, rx + tx, ry + ty, scale, gain, bias);
  const ImagePyramid ref = pyramid_of(ref_img), cur = pyramid_of(cur_img);
  TrackerParams tp;
  tp.levels = 4;
  DifferentialTracker tracker;
  tracker.configure(tp);
  int checked = 0;
  for (double py = 80; py <= 160; py += 20)
    for (double px = 110; px <= 210; px += 25) {
      PatchTemplate t;
      ASSERT_TRUE(tracker.make_template(ref, static_cast<float>(px), static_cast<float>(py), t));
      const double qx = rx + tx + scale * (px - rx), qy = ry + ty + scale * (py - ry);
      // Guess: the point where it was, shifted by the centre's motion; scale 1, no contrast change.
      const WarpState guess{static_cast<float>(px + tx), static_cast<float>(py + ty), 1.0F, 1.0F, 0.0F};
      const TrackResult r = tracker.track(cur, t, guess);
      ASSERT_TRUE(r.ok()) << px << "," << py << ": " << to_string(r.status);
      EXPECT_NEAR(r.warp.x, qx, 0.05) << px << "," << py;
      EXPECT_NEAR(r.warp.y, qy, 0.05) << px << "," << py;
      EXPECT_NEAR(r.warp.scale, scale, 0.005);
      EXPECT_NEAR(r.warp.gain, gain, 0.02);  // bilinear sampling of the magnified image softens it a little
      EXPECT_NEAR(r.warp.bias, bias, 3.0);
      EXPECT_LT(r.residual, 0.05);
      EXPECT_LT(r.covariance(0, 0), 0.01);
      ++checked;
    }
  EXPECT_EQ(checked, 25);
}

// Tracks of 96 points over a sequence whose light dims (gain 1 -> 0.55) and shifts (bias 0 -> 35)
// while the view drifts and zooms, always against the first frame's appearance.
double fraction_surviving(bool contrast) {
  const test::SyntheticTexture tex(11);
  TrackerParams tp;
  tp.estimate_contrast = contrast;
  DifferentialTracker tracker;
  tracker.configure(tp);
  ImagePyramid ref, cur;
  ref.configure(kW, kH, 3);
  cur.configure(kW, kH, 3);
  const auto first = test::render(tex, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0, 2.0, 100);
  ref.build(first.data(), kW);
  std::vector<PatchTemplate> templ;
  std::vector<WarpState> state;
  std::vector<bool> alive;
  for (int gy = 0; gy < 8; ++gy)
    for (int gx = 0; gx < 12; ++gx) {
      PatchTemplate t;
      const float x = 60.0F + 17.0F * static_cast<float>(gx), y = 50.0F + 20.0F * static_cast<float>(gy);
      if (!tracker.make_template(ref, x, y, t)) continue;
      templ.push_back(t);
      state.push_back({x, y, 1, 1, 0});
      alive.push_back(true);
    }
  const int frames = 40;
  for (int f = 1; f <= frames; ++f) {
    const double a = std::clamp((f - 10) / 20.0, 0.0, 1.0);  // the light changes over frames 10-30
    const double gain = 1.0 - 0.45 * a, bias = 35.0 * a, scale = 1.0 + 0.004 * f, dx = 0.6 * f, dy = -0.3 * f;
    const auto img = test::render(tex, kW, kH, 160, 120, 160 + dx, 120 + dy, scale, gain, bias, 2.0,
                                  static_cast<std::uint32_t>(100 + f));
    cur.build(img.data(), kW);
    for (std::size_t i = 0; i < templ.size(); ++i) {
      if (!alive[i]) continue;
      const TrackResult r = tracker.track(cur, templ[i], state[i]);
      const double qx = 160 + dx + scale * (templ[i].x - 160), qy = 120 + dy + scale * (templ[i].y - 120);
      if (!r.ok() || std::hypot(r.warp.x - qx, r.warp.y - qy) > 1.0) {
        alive[i] = false;
        continue;
      }
      state[i] = r.warp;
    }
  }
  double n = 0;
  for (bool b : alive) n += b ? 1 : 0;
  return n / static_cast<double>(alive.size());
}

TEST(DifferentialTracker, ContrastCompensationKeepsTracksThroughALightChange) {
  const double with = fraction_surviving(true), without = fraction_surviving(false);
  std::printf("tracks kept through the light change: %.1f %% with the contrast model, %.1f %% without\n", 100 * with,
              100 * without);
  EXPECT_GE(with, 0.90);
  EXPECT_LT(without, 0.50);
}

TEST(DifferentialTracker, StopsOnAFlatPatchAtTheBorderAndOnAnotherAppearance) {
  const test::SyntheticTexture tex(3), other(4);
  const auto ref_img = test::render(tex, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0);
  const ImagePyramid ref = pyramid_of(ref_img);
  DifferentialTracker tracker;
  tracker.configure({});
  PatchTemplate t;
  ASSERT_TRUE(tracker.make_template(ref, 160, 120, t));
  EXPECT_FALSE(tracker.make_template(ref, 3, 120, t = {}));  // the patch does not fit
  ASSERT_TRUE(tracker.make_template(ref, 160, 120, t));

  const ImagePyramid flat = pyramid_of(std::vector<std::uint8_t>(kW * kH, 90));
  EXPECT_EQ(tracker.track(flat, t, {160, 120, 1, 1, 0}).status, TrackStatus::IllConditioned);

  const ImagePyramid same = pyramid_of(ref_img);
  EXPECT_EQ(tracker.track(same, t, {316, 120, 1, 1, 0}).status, TrackStatus::OutOfImage);
  EXPECT_TRUE(tracker.track(same, t, {161.5F, 119, 1, 1, 0}).ok());

  const ImagePyramid changed = pyramid_of(test::render(other, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0));
  const TrackResult r = tracker.track(changed, t, {160, 120, 1, 1, 0});
  EXPECT_FALSE(r.ok()) << r.residual;
}

TEST(DifferentialTracker, TrackAndTemplateAllocateNothing) {
  const test::SyntheticTexture tex(5);
  const auto a = test::render(tex, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0);
  const auto b = test::render(tex, kW, kH, 160, 120, 162, 121, 1.05, 0.9, 5.0);
  ImagePyramid ref, cur;
  ref.configure(kW, kH, 3);
  cur.configure(kW, kH, 3);
  DifferentialTracker tracker;
  tracker.configure({});
  PatchTemplate t;
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const std::uint64_t before = runtime::thread_allocations();
  int ok = 0;
  for (int i = 0; i < 20; ++i) {
    ref.build(a.data(), kW);
    cur.build(b.data(), kW);
    tracker.make_template(ref, 100.0F + static_cast<float>(i) * 5, 120, t);
    ok += tracker.track(cur, t, {100.0F + static_cast<float>(i) * 5, 120, 1, 1, 0}).ok() ? 1 : 0;
  }
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
  EXPECT_GT(ok, 15);
}

}  // namespace
}  // namespace robot::path_following
