// The ego-motion models and their robust estimation: exact recovery from clean correspondences,
// the robust methods against 30 % of the points moving on their own (where plain least squares
// fails), and pyramidal LK with the forward-backward check on an image moved by a known homography.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/moving_objects/ego_motion.hpp"
#include "estimation/moving_objects/motion_models.hpp"
#include "estimation/moving_objects/robust_motion_estimator.hpp"
#include "estimation/moving_objects/sampling.hpp"
#include "estimation/moving_objects/test/synthetic_images.hpp"

namespace mo = robot::moving_objects;
using mo::Point2f;

namespace {

Eigen::Matrix3d example_homography() {
  Eigen::Matrix3d H = mo::test::camera_rotation_homography(260, 160, 120, 0.03, -0.01, 0.005);
  Eigen::Matrix3d T;  // plus a little translation and perspective (a tilted plane)
  T << 1.01, 0.004, 1.5, -0.003, 0.995, -0.8, 2e-5, -1e-5, 1;
  H = T * H;
  return H / H(2, 2);
}

Point2f apply(const Eigen::Matrix3d& H, const Point2f& p) {
  const Eigen::Vector2d q = (H * Eigen::Vector3d(p.x, p.y, 1)).hnormalized();
  return {static_cast<float>(q.x()), static_cast<float>(q.y())};
}

// n points over a 320 x 240 image, a fraction of them displaced as if on a walking person.
void correspondences(const Eigen::Matrix3d& H, int n, double outlier_fraction, double noise_px, std::vector<Point2f>& a, std::vector<Point2f>& b) {
  a.clear();
  b.clear();
  mo::SeededRng rng(5);
  const int outliers = static_cast<int>(outlier_fraction * n);
  for (int i = 0; i < n; ++i) {
    Point2f p{static_cast<float>(10 + 300 * rng.uniform()), static_cast<float>(10 + 220 * rng.uniform())};
    Point2f q = apply(H, p);
    q.x += static_cast<float>(noise_px * rng.normal());
    q.y += static_cast<float>(noise_px * rng.normal());
    if (i < outliers) {  // a coherent blob moving 6-10 px to the right and a little down
      p = {static_cast<float>(140 + 40 * rng.uniform()), static_cast<float>(60 + 150 * rng.uniform())};
      q = apply(H, p);
      q.x += static_cast<float>(6 + 4 * rng.uniform());
      q.y += static_cast<float>(1 + 2 * rng.uniform());
    }
    a.push_back(p);
    b.push_back(q);
  }
}

double fit_error(mo::MotionModel model, mo::RobustMethod method, const Eigen::Matrix3d& H, const std::vector<Point2f>& a,
                 const std::vector<Point2f>& b, mo::MotionEstimate* out = nullptr) {
  mo::RobustMotionEstimator est;
  mo::RobustMotionParams p;
  p.model = model;
  p.method = method;
  est.configure(p, static_cast<int>(a.size()));
  const mo::MotionEstimate e = est.estimate(a, b);
  if (out) *out = e;
  return mo::mean_transfer_difference(e.H, H, 320, 240);
}

}  // namespace

TEST(MotionModels, PerspectiveFitRecoversAnExactHomography) {
  const Eigen::Matrix3d H = example_homography();
  std::vector<Point2f> a, b;
  correspondences(H, 60, 0.0, 0.0, a, b);
  std::vector<std::int32_t> idx(a.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::int32_t>(i);
  Eigen::Matrix3d G;
  ASSERT_TRUE(mo::fit_motion(mo::MotionModel::Perspective, a, b, idx, G));
  EXPECT_DOUBLE_EQ(G(2, 2), 1.0);
  EXPECT_LT(mo::mean_transfer_difference(G, H, 320, 240), 1e-3);
  // Four points are enough, three are not.
  ASSERT_TRUE(mo::fit_motion(mo::MotionModel::Perspective, a, b, std::span<const std::int32_t>(idx.data(), 4), G));
  EXPECT_LT(mo::mean_transfer_difference(G, H, 320, 240), 1e-2);
  EXPECT_FALSE(mo::fit_motion(mo::MotionModel::Perspective, a, b, std::span<const std::int32_t>(idx.data(), 3), G));
}

TEST(MotionModels, AffineAndEuclideanFitWhatTheyCanAndNoMore) {
  // A pure image rotation + translation: all three models recover it.
  Eigen::Matrix3d E;
  const double th = 0.04;
  E << std::cos(th), -std::sin(th), 3.0, std::sin(th), std::cos(th), -2.0, 0, 0, 1;
  std::vector<Point2f> a, b;
  correspondences(E, 50, 0.0, 0.0, a, b);
  for (auto m : {mo::MotionModel::Euclidean, mo::MotionModel::Affine, mo::MotionModel::Perspective})
    EXPECT_LT(fit_error(m, mo::RobustMethod::None, E, a, b), 1e-3) << mo::to_string(m);
  // A perspective homography: the affine model is close, the Euclidean one is not, the
  // perspective one is exact.
  const Eigen::Matrix3d H = example_homography();
  correspondences(H, 80, 0.0, 0.0, a, b);
  const double ee = fit_error(mo::MotionModel::Euclidean, mo::RobustMethod::None, H, a, b);
  const double ea = fit_error(mo::MotionModel::Affine, mo::RobustMethod::None, H, a, b);
  const double ep = fit_error(mo::MotionModel::Perspective, mo::RobustMethod::None, H, a, b);
  EXPECT_LT(ep, 1e-3);
  EXPECT_GT(ea, 10 * ep);
  EXPECT_GT(ee, ea);
}

TEST(RobustMotion, TwoPassRansacAndLmedsResistThirtyPercentOnAMover) {
  const Eigen::Matrix3d H = example_homography();
  std::vector<Point2f> a, b;
  correspondences(H, 200, 0.3, 0.3, a, b);
  const double ls = fit_error(mo::MotionModel::Perspective, mo::RobustMethod::None, H, a, b);
  EXPECT_GT(ls, 1.5) << "least squares on all points should be dragged off by the mover";
  for (auto m : {mo::RobustMethod::TwoPass, mo::RobustMethod::Ransac, mo::RobustMethod::Lmeds}) {
    mo::MotionEstimate e;
    const double err = fit_error(mo::MotionModel::Perspective, m, H, a, b, &e);
    EXPECT_LT(err, 1.0) << mo::to_string(m);
    EXPECT_TRUE(e.healthy) << mo::to_string(m);
    EXPECT_GE(e.inliers, 120) << mo::to_string(m);
    EXPECT_LE(e.inliers, 150) << mo::to_string(m) << ": the mover's points must not be inliers";
  }
}

TEST(RobustMotion, SameSeedSameResult) {
  const Eigen::Matrix3d H = example_homography();
  std::vector<Point2f> a, b;
  correspondences(H, 150, 0.3, 0.5, a, b);
  mo::MotionEstimate e1, e2;
  fit_error(mo::MotionModel::Perspective, mo::RobustMethod::Ransac, H, a, b, &e1);
  fit_error(mo::MotionModel::Perspective, mo::RobustMethod::Ransac, H, a, b, &e2);
  EXPECT_EQ(e1.H, e2.H);
  EXPECT_EQ(e1.inliers, e2.inliers);
}

TEST(RobustMotion, TooFewPointsIsUnhealthyNotACrash) {
  mo::RobustMotionEstimator est;
  est.configure({}, 10);
  std::vector<Point2f> a{{1, 1}, {5, 5}}, b{{1, 1}, {5, 5}};
  const mo::MotionEstimate e = est.estimate(a, b);
  EXPECT_FALSE(e.healthy);
  EXPECT_EQ(e.H, Eigen::Matrix3d::Identity());
}

TEST(EgoMotion, CornersAndPyramidalLkRecoverTheImageMotion) {
  const Eigen::Matrix3d H = example_homography();
  mo::test::Grey a(320, 240), b(320, 240);
  mo::test::render_plane(a, Eigen::Matrix3d::Identity(), 11, 1.5, 1);
  mo::test::render_plane(b, H, 11, 1.5, 2);
  mo::EgoMotion ego;
  ego.configure(320, 240, {});
  ego.step(a.data(), a.w);
  const mo::MotionEstimate& e = ego.step(b.data(), b.w);
  ASSERT_TRUE(e.healthy);
  EXPECT_GT(ego.corners(), 150);
  EXPECT_GT(e.inliers, 0.8 * ego.corners());
  EXPECT_LT(mo::mean_transfer_difference(e.H, H, 320, 240), 0.3);
  // Every tracked pair agrees with the true motion to a fraction of a pixel.
  double worst = 0;
  for (std::size_t i = 0; i < ego.from().size(); ++i) {
    const Point2f q = apply(H, ego.from()[i]);
    worst = std::max(worst, static_cast<double>(std::hypot(q.x - ego.to()[i].x, q.y - ego.to()[i].y)));
  }
  EXPECT_LT(worst, 0.7);
}

TEST(EgoMotion, ForwardBackwardCheckRejectsAnOccludedPatch) {
  // Between the frames a square appears over part of the texture: points there cannot be tracked
  // back, and the forward-backward check must drop them (without it most would be kept).
  mo::test::Grey a(320, 240), b(320, 240);
  mo::test::render_plane(a, Eigen::Matrix3d::Identity(), 11, 1.0, 1);
  mo::test::render_plane(b, Eigen::Matrix3d::Identity(), 11, 1.0, 2);
  mo::test::paste_square(b, 100, 60, 80, 99);
  auto count_inside = [&](bool fb) {
    mo::EgoMotionParams p;
    p.lk.forward_backward = fb;
    p.lk.max_residual = 1e9;
    mo::EgoMotion ego;
    ego.configure(320, 240, p);
    ego.step(a.data(), a.w);
    ego.step(b.data(), b.w);
    int inside = 0;
    for (const Point2f& q : ego.from()) inside += q.x > 108 && q.x < 172 && q.y > 68 && q.y < 132;
    return inside;
  };
  EXPECT_GT(count_inside(false), 3);
  EXPECT_LE(count_inside(true), 1);
}
