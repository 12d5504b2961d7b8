// The reconstruction's pieces on their own: FAST's cap and spread, the point EKF's analytic
// Jacobian and convergence, the guided matcher's cost and greedy assignment, the multi-baseline
// depth search on rendered frames, and the roll/pitch correction on synthetic correspondences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "estimation/filters/point_feature_ekf.hpp"
#include "estimation/scene_reconstruction/attitude_correction.hpp"
#include "estimation/scene_reconstruction/feature_map_link.hpp"
#include "estimation/scene_reconstruction/guided_matcher.hpp"
#include "estimation/scene_reconstruction/multi_baseline_depth.hpp"
#include "estimation/scene_reconstruction/obstacle_grid.hpp"
#include "estimation/scene_reconstruction/test/synthetic_corridor.hpp"
#include "estimation/vision/fast_detector.hpp"

namespace robot::scene {
namespace {

using test::base_at;

TEST(FastDetector, CapAndSpreadOverTheGrid) {
  render::Renderer r;
  const render::CameraIntrinsics k = test::corridor_intrinsics();
  r.configure(k);
  const render::Scene s = test::corridor_scene();
  std::vector<std::uint8_t> img;
  test::render_grey(r, s, base_at(0) * test::corridor_base_to_optical(), img, 1);
  vision::FastDetector fast;
  vision::FastParams p;
  p.max_corners = 300;
  fast.configure(k.width, k.height, p);
  const auto corners = fast.detect(img.data(), k.width);
  ASSERT_GT(corners.size(), 250u);
  EXPECT_LE(corners.size(), 300u);
  std::set<int> cells;
  std::vector<int> per_cell(static_cast<std::size_t>(p.grid_cols * p.grid_rows), 0);
  for (const auto& c : corners) {
    const int cell = (c.y / 40) * p.grid_cols + c.x / 40;
    cells.insert(cell);
    ++per_cell[static_cast<std::size_t>(cell)];
    EXPECT_GE(c.x, p.border_px);
    EXPECT_LT(c.x, k.width - p.border_px);
  }
  EXPECT_GT(cells.size(), static_cast<std::size_t>(0.8 * p.grid_cols * p.grid_rows));  // spread over the view
  for (int n : per_cell) EXPECT_LE(n, 2);  // ceil(300 / 192)
}

TEST(FastDetector, FindsTheCornerOfASquare) {
  std::vector<std::uint8_t> img(64 * 64, 40);
  for (int y = 32; y < 64; ++y)
    for (int x = 32; x < 64; ++x) img[static_cast<std::size_t>(y * 64 + x)] = 200;
  vision::FastDetector fast;
  vision::FastParams p;
  p.grid_cols = p.grid_rows = 1;
  fast.configure(64, 64, p);
  const auto c = fast.detect(img.data(), 64);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].x, 32, 1);
  EXPECT_NEAR(c[0].y, 32, 1);
}

TEST(PointFeatureEkf, AnalyticJacobianMatchesNumeric) {
  const Eigen::Isometry3d T = base_at(0.3, 0.1, 0.2) * test::corridor_base_to_optical();
  const filters::PinholeK k{554, 554, 319.5, 239.5};
  const Eigen::Vector3d x(3.0, 0.4, 0.2);
  Eigen::Vector2d p0;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(filters::PointFeatureEkf::project(x, T, k, p0, &J));
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[i] = 1e-6;
    Eigen::Vector2d p1;
    filters::PointFeatureEkf::project(x + d, T, k, p1);
    EXPECT_NEAR((p1 - p0).x() / 1e-6, J(0, i), 1e-3);
    EXPECT_NEAR((p1 - p0).y() / 1e-6, J(1, i), 1e-3);
  }
}

TEST(PointFeatureEkf, ConvergesFromAWrongDepthAsTheCameraMoves) {
  const filters::PinholeK k{554, 554, 319.5, 239.5};
  const Eigen::Vector3d truth(3.0, 0.4, 0.0);
  filters::PointFeatureEkf ekf;
  const Eigen::Isometry3d T0 = base_at(0) * test::corridor_base_to_optical();
  const Eigen::Vector3d dir = (truth - T0.translation()).normalized();
  ekf.init(T0.translation() + dir * 2.0, Eigen::Matrix3d::Identity() * 1e-4 + dir * dir.transpose() * 1.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.5);
  filters::PointEkfParams p;
  p.gate_chi2 = 1e9;
  for (int i = 1; i <= 40; ++i) {
    const Eigen::Isometry3d T = base_at(0.04 * i) * test::corridor_base_to_optical();
    Eigen::Vector2d z;
    filters::PointFeatureEkf::project(truth, T, k, z);
    ekf.update(z + Eigen::Vector2d(n(rng), n(rng)), T, k, p);
  }
  EXPECT_LT((ekf.position() - truth).norm(), 0.05);
}

TEST(PointFeatureEkf, TheGateFloorAdmitsAPixelOfPoseErrorButNotAMismatch) {
  // A converged filter told its pixels are good to 0.2 px: without a floor its gate (chi2 16, 4
  // sigma) refuses a sighting 1.5 px off, which is a frame whose pose is a few tenths of a degree off.
  const filters::PinholeK k{554, 554, 319.5, 239.5};
  const Eigen::Vector3d x(3.0, 0.4, 0.0);
  const Eigen::Isometry3d T = base_at(0.5) * test::corridor_base_to_optical();
  Eigen::Vector2d z;
  ASSERT_TRUE(filters::PointFeatureEkf::project(x, T, k, z));
  filters::PointEkfParams tight;
  tight.pixel_sigma = 0.2;
  filters::PointEkfParams floored = tight;
  floored.gate_floor_px = 0.6;
  auto converged = [&] {
    filters::PointFeatureEkf e;
    e.init(x, Eigen::Matrix3d::Identity() * 1e-6);
    return e;
  };
  filters::PointFeatureEkf a = converged(), b = converged(), c = converged();
  EXPECT_FALSE(a.update(z + Eigen::Vector2d(1.5, 0), T, k, tight));
  EXPECT_TRUE(b.update(z + Eigen::Vector2d(1.5, 0), T, k, floored));
  EXPECT_FALSE(c.update(z + Eigen::Vector2d(5.0, 0), T, k, floored));  // a neighbouring corner
  // The update itself still weighs the sighting at 0.2 px.
  EXPECT_GT((b.position() - x).norm(), 0.0);
}

TEST(GuidedMatcher, CheapestHypothesisWinsAndEachCornerOnce) {
  GuidedMatcher m;
  GuidedMatchParams p;
  m.configure(p, 4, 8, 100, 100);
  std::vector<std::uint8_t> img(100 * 100, 100);
  Patch flat;
  flat.fill(100);
  // Two features predicted near the same two corners; feature 0 sits on corner 0, feature 1 nearer corner 0 too,
  // but corner 0 goes to the cheaper feature and feature 1 takes corner 1.
  std::vector<MatchQuery> q(2);
  q[0] = {{50, 50}, {50, 50}, Eigen::Vector3d::Zero(), &flat};
  q[1] = {{52, 50}, {51, 50}, Eigen::Vector3d::Zero(), &flat};
  std::vector<MatchCandidate> c = {{{50, 50}, {50, 50}}, {{58, 50}, {58, 50}}, {{95, 95}, {95, 95}}};
  const auto a = m.match(q, c, img.data(), 100);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], 0);
  EXPECT_EQ(a[1], 1);
  // The epipolar term: with a line through corner 1 only, it beats a corner nearer the prediction.
  q.resize(1);
  q[0] = {{50, 50}, {53, 50}, Eigen::Vector3d(1, 0, -58), &flat};  // x = 58
  c = {{{50, 50}, {50, 50}}, {{58, 50}, {58, 50}}};
  EXPECT_EQ(m.match(q, c, img.data(), 100)[0], 1);
  // Nothing within the maximum image speed: no match.
  q[0] = {{10, 10}, {10, 10}, Eigen::Vector3d::Zero(), &flat};
  EXPECT_EQ(m.match(q, c, img.data(), 100)[0], -1);
}

TEST(MultiBaselineDepth, FindsTheDepthOfFloorAndBoxPoints) {
  const render::CameraIntrinsics k = test::corridor_intrinsics();
  render::Renderer r;
  r.configure(k);
  const render::Scene s = test::corridor_scene();
  CameraRig rig;
  rig.set(k, test::corridor_base_to_optical());
  DepthSearchParams p;
  MultiBaselineDepth mbd;
  mbd.configure(p);
  FrameHistory h;
  h.configure(k.width, k.height, 9);
  std::vector<std::uint8_t> img;
  std::vector<float> depth;
  for (int i = 0; i < 9; ++i) {
    const Eigen::Isometry3d T = base_at(1.0 + 0.04 * i) * rig.base_to_optical;
    test::render_grey(r, s, T, img, static_cast<std::uint64_t>(i));
    h.push(img.data(), k.width, i, static_cast<std::uint32_t>(i), T);
    depth = r.depth_z_m();
  }
  int good = 0, tried = 0, valid = 0;
  for (int y = 60; y < 440; y += 40)
    for (int x = 60; x < 600; x += 40) {
      const DepthEstimate d = mbd.search(rig, h, x, y);
      ++tried;
      if (!d.valid) continue;
      ++valid;
      const double z = depth[static_cast<std::size_t>(y * k.width + x)];
      if (std::abs(d.depth_m - z) < 0.05 * z) ++good;
    }
  EXPECT_GT(valid, tried * 6 / 10);
  EXPECT_GT(good, valid * 9 / 10) << good << " of " << valid;
  // No parallax (the camera stood still): refused.
  FrameHistory still;
  still.configure(k.width, k.height, 9);
  for (int i = 0; i < 9; ++i) still.push(img.data(), k.width, i, static_cast<std::uint32_t>(i), base_at(1.32) * rig.base_to_optical);
  EXPECT_FALSE(mbd.search(rig, still, 320, 300).valid);
  // A flat image: refused.
  std::vector<std::uint8_t> grey(img.size(), 128);
  FrameHistory flat;
  flat.configure(k.width, k.height, 9);
  for (int i = 0; i < 9; ++i) flat.push(grey.data(), k.width, i, static_cast<std::uint32_t>(i), base_at(1.0 + 0.04 * i) * rig.base_to_optical);
  EXPECT_FALSE(mbd.search(rig, flat, 320, 300).valid);
}

TEST(AttitudeCorrection, RecoversRollAndPitchFromTheSampsonError) {
  // Eight draws of 150 correspondences with 0.5 px noise and 10 gross mismatches each. One draw's
  // error depends on which pairs the trimmed second pass keeps, so a bound on a single draw sat
  // within 1 % of its value on one platform (x86 2.1 mrad of roll, aarch64 3.0): the bounds are on
  // the median and the worst of the draws. Uncorrected, the roll error is the full 12 mrad.
  const Eigen::Isometry3d T_bo = test::corridor_base_to_optical();
  const Eigen::Isometry3d T_prev = camera_pose(base_at(1.0), 0.004, -0.006, T_bo);
  const double roll = 0.012, pitch = -0.015;  // about 0.7 and 0.9 degrees
  const Eigen::Isometry3d T_cur = camera_pose(base_at(1.04), roll, pitch, T_bo);
  std::vector<double> roll_err, pitch_err;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(1.5, 6.0), uy(-1.4, 1.4), uz(0.0, 1.0);
    std::normal_distribution<double> noise(0, 0.5 / 554);
    std::vector<CorrespondencePair> pairs;
    while (pairs.size() < 150) {
      const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng) < 0.7 ? 0.0 : uz(rng));
      const Eigen::Vector3d a = T_prev.inverse() * X, b = T_cur.inverse() * X;
      if (a.z() < 0.5 || b.z() < 0.5 || std::abs(a.x() / a.z()) > 0.55 || std::abs(a.y() / a.z()) > 0.42) continue;
      pairs.push_back({{a.x() / a.z() + noise(rng), a.y() / a.z() + noise(rng)}, {b.x() / b.z() + noise(rng), b.y() / b.z() + noise(rng)}});
    }
    for (int i = 0; i < 10; ++i) pairs[static_cast<std::size_t>(i)].cur += Eigen::Vector2d(0.02, -0.01);  // mismatches
    AttitudeCorrection ac;
    AttitudeParams p;
    p.estimate_yaw = false;  // the odometry's heading is exact here (the next test is about it)
    ac.configure(p);
    const AttitudeResult res = ac.estimate(T_prev, base_at(1.04), T_bo, 554, pairs);
    ASSERT_TRUE(res.valid) << seed;
    EXPECT_LT(res.rms_px_after, res.rms_px_before) << seed;
    roll_err.push_back(std::abs(res.roll_rad - roll));
    pitch_err.push_back(std::abs(res.pitch_rad - pitch));
    std::printf("draw %u: roll error %.4f, pitch error %.4f rad\n", seed, roll_err.back(), pitch_err.back());
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(roll_err), 0.003);  // roll suffers most from the mismatches
  EXPECT_LT(median(pitch_err), 0.0015);
  EXPECT_LT(*std::max_element(roll_err.begin(), roll_err.end()), 0.005);
  EXPECT_LT(*std::max_element(pitch_err.begin(), pitch_err.end()), 0.0015);
}

// Correspondences and anchors of one frame pair: points on the floor and on boxes ahead of a camera
// driving straight on, with this much pixel noise; every third point is also an anchor, its 3D
// estimate off by anchor_noise_m (its sigma as the reconstructor states it).
struct PairDraw {
  std::vector<CorrespondencePair> pairs;
  std::vector<AnchorPoint> anchors;
};
PairDraw draw_pairs(unsigned seed, const Eigen::Isometry3d& T_prev, const Eigen::Isometry3d& T_cur, double anchor_noise_m,
                    std::size_t n = 150, double noise_px = 0.5) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(1.5, 6.0), uy(-1.4, 1.4), uz(0.0, 1.0);
  std::normal_distribution<double> noise(0, noise_px / 554), an(0, anchor_noise_m);
  PairDraw d;
  while (d.pairs.size() < n) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng) < 0.7 ? 0.0 : uz(rng));
    const Eigen::Vector3d a = T_prev.inverse() * X, b = T_cur.inverse() * X;
    if (a.z() < 0.5 || b.z() < 0.5 || std::abs(a.x() / a.z()) > 0.55 || std::abs(a.y() / a.z()) > 0.42) continue;
    const Eigen::Vector2d cur(b.x() / b.z() + noise(rng), b.y() / b.z() + noise(rng));
    d.pairs.push_back({{a.x() / a.z() + noise(rng), a.y() / a.z() + noise(rng)}, cur});
    const double spread_px = 554 * anchor_noise_m / (X - T_cur.translation()).norm();
    if (d.pairs.size() % 3 == 0)
      d.anchors.push_back({X + Eigen::Vector3d(an(rng), an(rng), an(rng)), cur, std::sqrt(noise_px * noise_px + spread_px * spread_px)});
  }
  return d;
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(AttitudeCorrection, AnchorsPinTheAttitudeOnAShortBaseline) {
  // Creeping (1.5 cm between frames): the rocking turns the body about base_link, so a degree moves
  // the camera (1.15 m up) by as much as the baseline, the translation's direction swings with the
  // angles and the Sampson error's minimum is a long, curved valley; on most draws the estimate
  // stops half-way (even without noise). A third of the points known in 3D to 5 mm fix the frame's
  // attitude absolutely. Eight draws at 0.3 px of noise; the error is the larger of the two angles'.
  const Eigen::Isometry3d T_bo = test::corridor_base_to_optical();
  const Eigen::Isometry3d T_prev = camera_pose(base_at(1.0), 0.004, -0.006, T_bo);
  const double roll = 0.012, pitch = -0.015;
  const Eigen::Isometry3d T_cur = camera_pose(base_at(1.015), roll, pitch, T_bo);
  std::vector<double> sampson_only, anchored;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const PairDraw d = draw_pairs(seed, T_prev, T_cur, 0.005, 90, 0.3);
    AttitudeCorrection ac;
    ac.configure(AttitudeParams{});
    const AttitudeResult a = ac.estimate(T_prev, base_at(1.015), T_bo, 554, d.pairs);
    const AttitudeResult b = ac.estimate(T_prev, base_at(1.015), T_bo, 554, d.pairs, d.anchors);
    ASSERT_TRUE(a.valid && b.valid) << seed;
    EXPECT_EQ(b.anchors, static_cast<int>(d.anchors.size()));
    sampson_only.push_back(std::max(std::abs(a.roll_rad - roll), std::abs(a.pitch_rad - pitch)));
    anchored.push_back(std::max(std::abs(b.roll_rad - roll), std::abs(b.pitch_rad - pitch)));
    std::printf("draw %u: Sampson only %.4f rad, with %zu anchors %.4f rad\n", seed, sampson_only.back(), d.anchors.size(),
                anchored.back());
  }
  EXPECT_LT(median_of(anchored), 0.2 * median_of(sampson_only));
  EXPECT_LT(*std::max_element(anchored.begin(), anchored.end()), *std::max_element(sampson_only.begin(), sampson_only.end()));
}

TEST(AttitudeCorrection, AHeadingErrorOfTheOdometryIsCorrectedNotReadAsRoll) {
  // The base really turned 0.15 degrees less than the odometry says between the frames (a wheel a
  // per cent small does that in a few frames). Estimated beside roll and pitch, the heading error is
  // found and roll stays right; left out, the camera tilted 30 degrees down reads it partly as roll.
  const Eigen::Isometry3d T_bo = test::corridor_base_to_optical();
  const Eigen::Isometry3d T_prev = camera_pose(base_at(1.0), 0.004, -0.006, T_bo);
  const double roll = 0.012, pitch = -0.015, heading_error = 0.0026;
  const Eigen::Isometry3d odom = base_at(1.04);
  Eigen::Isometry3d truth = odom;
  truth.linear() = truth.linear() * Eigen::AngleAxisd(heading_error, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d T_cur = camera_pose(truth, roll, pitch, T_bo);
  std::vector<double> with_yaw, without, yaw_err;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const PairDraw d = draw_pairs(seed, T_prev, T_cur, 0.005);
    AttitudeParams p;
    AttitudeCorrection ac;
    ac.configure(p);
    const AttitudeResult a = ac.estimate(T_prev, odom, T_bo, 554, d.pairs, d.anchors);
    p.estimate_yaw = false;
    ac.configure(p);
    const AttitudeResult b = ac.estimate(T_prev, odom, T_bo, 554, d.pairs, d.anchors);
    ASSERT_TRUE(a.valid && b.valid) << seed;
    with_yaw.push_back(std::abs(a.roll_rad - roll));
    without.push_back(std::abs(b.roll_rad - roll));
    yaw_err.push_back(std::abs(a.yaw_rad - heading_error));
    std::printf("draw %u: roll error %.4f rad with the heading estimated (its error %.4f), %.4f without\n", seed, with_yaw.back(),
                yaw_err.back(), without.back());
  }
  EXPECT_LT(median_of(with_yaw), 0.5 * median_of(without));
  EXPECT_LT(median_of(yaw_err), 0.0005);
}

TEST(AttitudeCorrection, TheTravelIsTheBasesNotTheCameraCentresWhichThePitchMoves) {
  // 2.7 cm of driving (0.4 m/s at 15 Hz) while the body pitches back by a degree between the two
  // frames: the camera, 1.15 m up, ends up nearly where the level camera would be. The
  // correspondences say plenty; refusing the frame for "no translation" kept the old tilt.
  const Eigen::Isometry3d T_bo = test::corridor_base_to_optical();
  const Eigen::Isometry3d T_prev = camera_pose(base_at(1.0), 0.0, 0.0175, T_bo);
  const Eigen::Isometry3d T_cur = camera_pose(base_at(1.027), 0.0, 0.0, T_bo);
  ASSERT_LT((camera_pose(base_at(1.027), 0, 0, T_bo).translation() - T_prev.translation()).norm(), 0.01);
  const PairDraw d = draw_pairs(5, T_prev, T_cur, 0.0);
  AttitudeCorrection ac;
  ac.configure(AttitudeParams{});
  const AttitudeResult r = ac.estimate(T_prev, base_at(1.027), T_bo, 554, d.pairs);
  ASSERT_TRUE(r.valid);
  EXPECT_LT(std::abs(r.pitch_rad), 0.003);
  EXPECT_FALSE(ac.estimate(T_prev, base_at(1.0 + 0.005), T_bo, 554, d.pairs).valid);  // 5 mm: too little to say
}

TEST(ObstacleGrid, PointsAboveTheThresholdAreObstaclesAndTheNearestInTheCorridorIsFound) {
  ObstacleGrid g;
  ObstacleGridParams p;
  g.configure(p);
  for (int i = 0; i < 3; ++i) {
    g.add_point({2.05, 0.05, 0.3});
    g.add_point({3.05, 1.55, 0.5});  // beside the corridor
    g.add_point({1.05, 0.05, 0.1});  // floor
  }
  int c = 0, r = 0;
  ASSERT_TRUE(g.cell_of(2.05, 0.05, c, r));
  EXPECT_TRUE(g.is_obstacle(c, r));
  ASSERT_TRUE(g.cell_of(1.05, 0.05, c, r));
  EXPECT_FALSE(g.is_obstacle(c, r));
  EXPECT_TRUE(g.is_seen(c, r));
  const NearestObstacle n = g.nearest_in_corridor(base_at(0.5), 0.4, 4.0);
  ASSERT_TRUE(n.found);
  EXPECT_NEAR(n.distance_m, 1.55, 1e-6);
  EXPECT_FALSE(g.nearest_in_corridor(base_at(0.5, 0, M_PI), 0.4, 4.0).found);  // behind
}

TEST(ObstacleGrid, RemoveTakesBackWhatAddPointAdded) {
  ObstacleGrid g;
  ObstacleGridParams p;
  g.configure(p);
  const GridContribution a = g.add_point({2.05, 0.05, 0.3}), b = g.add_point({2.05, 0.05, 0.35}), f = g.add_point({2.05, 0.05, 0.05});
  EXPECT_TRUE(a.obstacle);
  EXPECT_FALSE(f.obstacle);
  EXPECT_EQ(a.cell, f.cell);
  EXPECT_EQ(g.contribution_of({2.05, 0.05, 0.3}), a);
  EXPECT_EQ(g.add_point({2.05, 0.05, 5.0}).cell, -1);   // above max_height_m: nothing added
  EXPECT_EQ(g.add_point({-50, 0, 0.3}).cell, -1);       // off the grid
  int c = 0, r = 0;
  ASSERT_TRUE(g.cell_of(2.05, 0.05, c, r));
  EXPECT_TRUE(g.is_obstacle(c, r));
  g.remove(b);
  EXPECT_EQ(g.cell(c, r).obstacle_points, 1);
  EXPECT_FALSE(g.is_obstacle(c, r));  // one obstacle point is not enough
  g.remove(a);
  g.remove(f);
  EXPECT_FALSE(g.is_seen(c, r));
  g.remove(f);  // nothing left to take: stays at zero
  EXPECT_EQ(g.cell(c, r).floor_points, 0);
}

// A mapped feature whose estimate is refined moves its contribution with it; one that is retired
// leaves its last contribution; a slot reused by another feature does not take the old one's back.
TEST(FeatureMapLink, FeaturesGoToTheMapThroughTheReconstructionsFrameInOdom) {
  // The reconstruction corrected the odometry's heading by 2 degrees: a box point 3 m ahead in its
  // frame lies 10 cm to the side in odom, where the robot's pose is; and as the correction grows,
  // the point's cell follows it at its next update.
  ObstacleGrid g;
  g.configure(ObstacleGridParams{});
  std::vector<SceneFeature> feats(2);  // a cell is an obstacle from two points
  for (std::size_t i = 0; i < feats.size(); ++i) {
    feats[i].state = FeatureState::Active;
    feats[i].id = static_cast<std::uint32_t>(i + 1);
    feats[i].ekf.init({3.0, 0.0, 0.4 + 0.1 * static_cast<double>(i)}, Eigen::Matrix3d::Identity() * 1e-4);
    feats[i].updated_this_frame = true;
  }
  auto turned = [](double deg) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  };
  FeatureMapLink link;
  link.configure(2);
  const std::int32_t converged[] = {0, 1};
  link.update(feats, converged, g, turned(2.0));
  int c = 0, r = 0;
  ASSERT_TRUE(g.cell_of(3.0 * std::cos(2.0 * M_PI / 180), 3.0 * std::sin(2.0 * M_PI / 180), c, r));
  EXPECT_TRUE(g.is_obstacle(c, r));
  ASSERT_TRUE(g.cell_of(3.0, 0.0, c, r));
  EXPECT_FALSE(g.is_seen(c, r));
  link.update(feats, {}, g, turned(6.0));
  ASSERT_TRUE(g.cell_of(3.0 * std::cos(6.0 * M_PI / 180), 3.0 * std::sin(6.0 * M_PI / 180), c, r));
  EXPECT_TRUE(g.is_obstacle(c, r));
  EXPECT_EQ(link.moved(), 2u);
}

TEST(FeatureMapLink, TheMapFollowsTheFeaturesEstimatesUntilTheyAreRetired) {
  ObstacleGrid g;
  ObstacleGridParams p;
  g.configure(p);
  std::vector<SceneFeature> feats(3);
  auto place = [&](std::size_t i, const Eigen::Vector3d& x) {
    feats[i].ekf.init(x, Eigen::Matrix3d::Identity() * 1e-4);
    feats[i].updated_this_frame = true;
  };
  for (std::size_t i = 0; i < feats.size(); ++i) {
    feats[i].state = FeatureState::Active;
    feats[i].id = static_cast<std::uint32_t>(i + 1);
  }
  // Two points of a box mapped 0.3 m too far and too high for the floor under them, one of the floor.
  place(0, {3.05, 0.05, 0.4});
  place(1, {3.05, 0.05, 0.5});
  place(2, {2.55, 0.05, 0.02});
  FeatureMapLink link;
  link.configure(static_cast<int>(feats.size()));
  const std::int32_t converged[] = {0, 1, 2};
  EXPECT_EQ(link.update(feats, converged, g), 3);
  EXPECT_EQ(link.live(), 3);
  int c = 0, r = 0;
  ASSERT_TRUE(g.cell_of(3.05, 0.05, c, r));
  EXPECT_TRUE(g.is_obstacle(c, r));
  EXPECT_NEAR(g.nearest_in_corridor(base_at(0), 0.4, 4.0).distance_m, 3.05, 1e-9);
  // Refined: the box is 0.3 m nearer than it was mapped.
  place(0, {2.75, 0.05, 0.4});
  place(1, {2.75, 0.05, 0.5});
  feats[2].updated_this_frame = false;
  EXPECT_EQ(link.update(feats, {}, g), 0);
  EXPECT_EQ(link.moved(), 2u);
  EXPECT_FALSE(g.is_seen(c, r));
  const NearestObstacle n = g.nearest_in_corridor(base_at(0), 0.4, 4.0);
  ASSERT_TRUE(n.found);
  EXPECT_NEAR(n.distance_m, 2.75, 1e-9);
  // A small refinement inside the same cell moves nothing.
  place(0, {2.76, 0.06, 0.41});
  link.update(feats, {}, g);
  EXPECT_EQ(link.moved(), 2u);
  // Retired (its slot freed), then the slot reused by a new feature far away: the box's point
  // stays in the map, and the new feature's updates do not take it back.
  feats[0].state = FeatureState::Free;
  link.update(feats, {}, g);
  EXPECT_EQ(link.live(), 2);
  feats[0].state = FeatureState::Active;
  feats[0].id = 10;
  place(0, {5.05, 1.05, 0.1});
  link.update(feats, {}, g);
  ASSERT_TRUE(g.cell_of(2.75, 0.05, c, r));
  EXPECT_EQ(g.cell(c, r).obstacle_points, 2);
  ASSERT_TRUE(g.cell_of(5.05, 1.05, c, r));
  EXPECT_FALSE(g.is_seen(c, r));  // not mapped: it has not converged
  // A floor point refined upwards becomes an obstacle point in the same cell: it changes class.
  place(2, {2.55, 0.05, 0.3});
  link.update(feats, {}, g);
  ASSERT_TRUE(g.cell_of(2.55, 0.05, c, r));
  EXPECT_EQ(g.cell(c, r).floor_points, 0);
  EXPECT_EQ(g.cell(c, r).obstacle_points, 1);
}

}  // namespace
}  // namespace robot::scene
