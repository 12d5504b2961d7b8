// Motion mask, particle tracker, stereo localisation and the dense block matcher on synthetic
// sequences with known answers, and the whole per-frame method allocating nothing after warm-up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/moving_objects/block_matcher.hpp"
#include "estimation/moving_objects/moving_object_tracker.hpp"
#include "estimation/moving_objects/test/synthetic_images.hpp"
#include "tests/support/allocation_counting.hpp"

namespace mo = robot::moving_objects;
using mo::test::Grey;

namespace {

Eigen::Matrix3d pan(double dx, double dy, double rot = 0) {
  Eigen::Matrix3d H;
  H << std::cos(rot), -std::sin(rot), dx, std::sin(rot), std::cos(rot), dy, 0, 0, 1;
  return H;
}

// Frame k of a panning camera over a textured wall, a dark target square walking right (in the
// world) and, from frame 20, a bright square crossing leftwards in front of it.
struct Sequence {
  static constexpr int kW = 320, kH = 240;
  double target_x(int k) const { return 60 + 3.0 * k - 1.5 * k; }  // image x: world motion minus the pan
  double distractor_x(int k) const { return 300 - 6.0 * (k - 20) - 1.5 * k; }
  void frame(int k, Grey& img) const {
    mo::test::render_plane(img, pan(-1.5 * k, 0.2 * k), 3, 1.5, k);
    mo::test::paste_rect(img, static_cast<int>(target_x(k)), 70 + static_cast<int>(0.2 * k), 44, 90, 50, 0, 0, 0.55);
    if (k >= 20) mo::test::paste_rect(img, static_cast<int>(distractor_x(k)), 60 + static_cast<int>(0.2 * k), 48, 100, 60, 0, 0, 1.7);
  }
};

}  // namespace

TEST(MotionMask, FindsTheMoverAndNotTheCompensatedBackground) {
  Grey a(320, 240), b(320, 240);
  const Eigen::Matrix3d H = pan(4.0, -1.0, 0.01);
  mo::test::render_plane(a, Eigen::Matrix3d::Identity(), 3, 1.5, 1);
  mo::test::render_plane(b, H, 3, 1.5, 2);
  mo::test::paste_square(a, 150, 80, 40, 50, 0, 0, 0.6);
  mo::test::paste_square(b, 162, 84, 40, 50, 0, 0, 0.6);  // moved 12 px beyond the pan
  mo::MotionMask mask;
  mask.configure(320, 240, {});
  mask.step(a.data(), a.w, b.data(), b.w, H);
  ASSERT_GE(mask.blobs().size(), 1U);
  const mo::MotionBlob& blob = mask.blobs()[0];
  EXPECT_NEAR(blob.cx, 162 + 20 - 6, 16);
  EXPECT_NEAR(blob.cy, 84 + 20, 14);
  const int inside = mask.count_in(140, 70, 215, 135);
  EXPECT_GT(inside, 500);
  EXPECT_LT(mask.moving_pixels() - inside, 200) << "background left after compensation";
  // The undefined border (the pan brings in 4 px on the left) is never motion.
  for (int y = 0; y < 240; ++y) EXPECT_EQ(mask.mask()[y * 320 + 2], 0);
  // Without compensation the whole textured background differs: the difference's noise level is
  // many times the compensated one's.
  const double sigma = mask.noise_sigma();
  mask.step(a.data(), a.w, b.data(), b.w, Eigen::Matrix3d::Identity());
  EXPECT_GT(mask.noise_sigma(), 4 * sigma);
}

TEST(ParticleTracker, AcquiresFollowsAndIsNotCapturedByACrossingDistractor) {
  const Sequence seq;
  Grey prev(320, 240), cur(320, 240);
  mo::MotionMask mask;
  mask.configure(320, 240, {});
  mo::ParticleTracker tr;
  mo::ParticleTrackerParams p;
  tr.configure(320, 240, p);
  seq.frame(0, prev);
  int tracking_frames = 0, captured = 0, acquired_at = -1;
  double last_err = 1e9;
  for (int k = 1; k < 45; ++k) {
    seq.frame(k, cur);
    const Eigen::Matrix3d H = pan(-1.5, 0.2);  // frame-to-frame camera motion (known here)
    mask.step(prev.data(), 320, cur.data(), 320, H);
    const mo::TrackEstimate& e = tr.step(k * 80'000'000LL, H, mask, cur.data(), 320);
    if (e.state == mo::TrackState::Tracking) {
      if (acquired_at < 0) acquired_at = k;
      ++tracking_frames;
      const double tx = seq.target_x(k) + 22, dx = seq.distractor_x(k) + 24;
      last_err = std::abs(e.window.cx - tx);
      // Captured: claiming (confidently) a position nearer the distractor than the target.
      if (k >= 20 && e.healthy && std::abs(e.window.cx - dx) < last_err) ++captured;
      if (std::getenv("TRACKER_DEBUG")) std::printf("k %d est %.1f target %.1f distractor %.1f conf %.2f\n", k, e.window.cx, tx, dx, e.confidence);
    }
    prev = cur;
  }
  EXPECT_GE(acquired_at, 1);
  EXPECT_LE(acquired_at, 6);
  EXPECT_GT(tracking_frames, 30);
  EXPECT_EQ(captured, 0);
  EXPECT_LT(last_err, 8.0);
}

TEST(ParticleTracker, AStillTargetIsKeptOnAppearance) {
  // The target walks, then stands still for 30 frames (no motion at all) while the camera pans.
  Grey prev(320, 240), cur(320, 240);
  auto frame = [](int k, Grey& img) {
    mo::test::render_plane(img, pan(-1.0 * k, 0), 3, 1.5, k);
    const double x = k < 10 ? 80 + 4.0 * k - k : 120 - k;  // walking, then still in the world
    mo::test::paste_rect(img, static_cast<int>(x), 70, 44, 90, 50, 0, 0, 0.55);
  };
  mo::MotionMask mask;
  mask.configure(320, 240, {});
  mo::ParticleTracker tr;
  tr.configure(320, 240, {});
  frame(0, prev);
  for (int k = 1; k < 45; ++k) {
    frame(k, cur);
    mask.step(prev.data(), 320, cur.data(), 320, pan(-1.0, 0));
    tr.step(k * 80'000'000LL, pan(-1.0, 0), mask, cur.data(), 320);
    prev = cur;
  }
  EXPECT_EQ(tr.estimate().state, mo::TrackState::Tracking);
  EXPECT_NEAR(tr.estimate().window.cx, 120 - 44 + 22, 8.0);
}

TEST(StereoLocaliser, TriangulatesTheTargetAndIgnoresTheWallBehind) {
  const mo::StereoRig rig{260, 260, 160, 120, 0.12};
  Grey left(320, 240), right(320, 240);
  // Wall at disparity 8 (3.9 m), a target square at disparity 30 (1.04 m), 60 px wide.
  mo::test::render_plane(left, Eigen::Matrix3d::Identity(), 4, 1.0, 1);
  mo::test::render_plane(right, pan(-8, 0), 4, 1.0, 2);
  mo::test::paste_square(left, 140, 80, 60, 51, 0, 0, 0.8);
  mo::test::paste_square(right, 110, 80, 60, 51, 0, 0, 0.8);
  mo::StereoLocaliser loc;
  loc.configure(rig, {});
  const mo::ImageWindow win{170, 110, 36, 36};  // a little wider than the square
  const mo::StereoFix f = loc.locate(left.data(), right.data(), 320, 320, 240, win);
  ASSERT_TRUE(f.ok);
  const double z_true = 260 * 0.12 / 30;
  EXPECT_NEAR(f.p_cam.z(), z_true, 0.02 * z_true);
  EXPECT_NEAR(f.disparity_px, 30, 0.3);
  // The mean of the accepted points, within a few pixels of the square's centre.
  EXPECT_NEAR(f.bearing_rad, std::atan2(-(170 - 160) * z_true / 260, z_true), 0.015);
  EXPECT_GT(f.accepted, 20);
  EXPECT_GT(f.distance_std_m, 0);
  // With a prior at the wall's disparity the target is not found there: the fix is the wall.
  const mo::StereoFix w = loc.locate(left.data(), right.data(), 320, 320, 240, {60, 110, 30, 30}, 8.0);
  ASSERT_TRUE(w.ok);
  EXPECT_NEAR(w.disparity_px, 8, 0.3);
  // Least-squares triangulation of an exact correspondence.
  const Eigen::Vector3d P = mo::triangulate_rectified(rig, 200, 180, 100);
  EXPECT_NEAR(P.z(), 260 * 0.12 / 20, 1e-9);
  EXPECT_NEAR(P.x(), (200 - 160) * P.z() / 260, 1e-9);
}

TEST(BlockMatcher, DenseDisparityOfTwoPlanes) {
  Grey left(320, 240), right(320, 240);
  mo::test::render_plane(left, Eigen::Matrix3d::Identity(), 4, 1.0, 1);
  mo::test::render_plane(right, pan(-8, 0), 4, 1.0, 2);
  mo::test::paste_square(left, 140, 80, 60, 51, 0, 0, 0.8);
  mo::test::paste_square(right, 110, 80, 60, 51, 0, 0, 0.8);
  mo::BlockMatcher bm;
  bm.configure(320, 240, {});
  std::vector<std::uint16_t> d(320 * 240);
  const mo::DisparityStats st = bm.compute(left.data(), right.data(), 320, d.data());
  EXPECT_GT(st.valid_fraction, 0.6);
  int good = 0, bad = 0;
  for (int y = 90; y < 130; ++y)
    for (int x = 150; x < 190; ++x) {
      const std::uint16_t v = d[static_cast<std::size_t>(y * 320 + x)];
      if (v == 0) continue;
      (std::abs(v / 256.0 - 30) < 1.0 ? good : bad)++;
    }
  EXPECT_GT(good, 10 * bad + 100);
  const std::uint16_t wall = d[static_cast<std::size_t>(200 * 320 + 60)];
  if (wall) {
    EXPECT_NEAR(wall / 256.0, 8, 1.0);
  }
}

namespace {

// A stereo pair per frame, fixed camera: a textured wall at disparity 8, the target (disparity 16,
// 1.95 m) walking right, and from frame 20 a look-alike -- the same texture, so the appearance
// histogram cannot tell them apart -- nearer the camera (disparity 30, 1.04 m) crossing leftwards
// in front of it, covering it from about frame 47 to 58.
struct StereoCrossing {
  static constexpr int kTargetD = 16, kNearD = 30;
  double target_x(int k) const { return 60 + 2.0 * k; }
  double crosser_x(int k) const { return 300 - 6.0 * (k - 20); }
  void frame(int k, Grey& left, Grey& right) const {
    mo::test::render_plane(left, Eigen::Matrix3d::Identity(), 3, 1.5, 2 * k);
    mo::test::render_plane(right, pan(-8, 0), 3, 1.5, 2 * k + 1);
    const int tx = static_cast<int>(target_x(k));
    mo::test::paste_rect(left, tx, 60, 44, 100, 50, 0, 0, 0.9);
    mo::test::paste_rect(right, tx - kTargetD, 60, 44, 100, 50, 0, 0, 0.9);
    if (k >= 20) {
      const int cx = static_cast<int>(crosser_x(k));
      mo::test::paste_rect(left, cx, 50, 56, 120, 50, 0, 0, 0.9);
      mo::test::paste_rect(right, cx - kNearD, 50, 56, 120, 50, 0, 0, 0.9);
    }
  }
};

struct CrossingResult {
  int captured = 0, healthy_after = 0, occluded = 0, rejected = 0;
  double last_err = 1e9;
  mo::TrackState last_state = mo::TrackState::Searching;
};

CrossingResult run_stereo_crossing(bool identity_checks) {
  const StereoCrossing seq;
  Grey left(320, 240), right(320, 240);
  mo::MovingObjectParams p;
  p.identity_checks = identity_checks;
  mo::MovingObjectTracker t;
  t.configure(320, 240, {260, 260, 160, 120, 0.12}, p);
  CrossingResult r;
  for (int k = 0; k < 90; ++k) {
    seq.frame(k, left, right);
    const mo::TargetObservation& o = t.step(k * 80'000'000LL, left.data(), right.data(), 320);
    const double tx = seq.target_x(k) + 22, cx = seq.crosser_x(k) + 28;
    r.occluded += o.occluded;
    r.rejected += o.depth_rejected;
    if (o.healthy) {
      // Captured: claiming (healthy) a position nearer the look-alike than the target.
      if (k >= 20 && std::abs(o.track.window.cx - cx) < std::abs(o.track.window.cx - tx)) ++r.captured;
      if (k >= 70) ++r.healthy_after;
      r.last_err = std::abs(o.track.window.cx - tx);
    }
    if (std::getenv("TRACKER_DEBUG"))
      std::printf("k %d st %s healthy %d occ %d rej %d est %.1f target %.1f crosser %.1f conf %.2f z %.2f\n", k, mo::to_string(o.track.state),
                  o.healthy, o.occluded, o.depth_rejected, o.track.window.cx, tx, cx, o.track.confidence, o.fix.ok ? o.fix.p_cam.z() : 0.0);
  }
  r.last_state = t.tracker().estimate().state;
  return r;
}

}  // namespace

TEST(MovingObjectTracker, ALookAlikeCrossingNearerDoesNotCaptureTheTrack) {
  // The same crossing with the identity checks (occluder search nearer than the target, depth gate,
  // re-acquisition by appearance and depth) and without them (appearance and motion only).
  const CrossingResult with = run_stereo_crossing(true);
  const CrossingResult without = run_stereo_crossing(false);
  std::printf("[ figures  ] look-alike crossing: with identity checks %d captured frames (%d occluded, %d rejected, %d healthy after, "
              "last error %.1f px); without %d captured\n",
              with.captured, with.occluded, with.rejected, with.healthy_after, with.last_err, without.captured);
  EXPECT_GT(without.captured, 5) << "the look-alike does not capture the published tracker: the test shows nothing";
  EXPECT_EQ(with.captured, 0);
  EXPECT_GE(with.occluded, 3) << "the nearer person was not seen as an occluder";
  EXPECT_GE(with.rejected, 1);
  EXPECT_EQ(with.last_state, mo::TrackState::Tracking) << "not re-acquired after the crossing";
  EXPECT_GE(with.healthy_after, 15);
  EXPECT_LT(with.last_err, 30.0) << "not on the target (44 px wide) at the end";
}

TEST(MovingObjectTracker, StepAllocatesNothingAfterWarmUp) {
  ROBOT_CHECK_ALLOCATION_COUNTING(robot::runtime::allocation_counting_active(), robot::runtime::malloc_counting_active());
  const Sequence seq;
  std::vector<Grey> frames;
  for (int k = 0; k < 40; ++k) {
    frames.emplace_back(320, 240);
    seq.frame(k, frames.back());
  }
  Grey right(320, 240);
  mo::test::render_plane(right, pan(-8, 0), 3, 1.5, 3);
  mo::MovingObjectTracker t;
  t.configure(320, 240, {260, 260, 160, 120, 0.12}, {});
  std::uint64_t after_warmup = 0;
  int tracked = 0;
  for (int k = 0; k < 40; ++k) {
    const std::uint64_t before = robot::runtime::thread_allocations();
    const mo::TargetObservation& o = t.step(k * 80'000'000LL, frames[static_cast<std::size_t>(k)].data(), right.data(), 320);
    if (k >= 5) after_warmup += robot::runtime::thread_allocations() - before;
    tracked += o.track.state == mo::TrackState::Tracking;
  }
  EXPECT_EQ(after_warmup, 0U);
  EXPECT_GT(tracked, 20) << "the run must exercise the tracking path too";
}
