// Templates, visibility, SSD search and occlusion, and the tracker on rendered sequences.
#include <gtest/gtest.h>

#include <cmath>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/articulated_tracking/articulated_tracker.hpp"
#include "estimation/articulated_tracking/test/synthetic_view.hpp"
#include "estimation/articulated_tracking/test/test_arm.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::articulated {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(TemplateRenderer, OnlyFacesTowardsTheCameraAreVisibleAndOffScreenFeaturesAreSkipped) {
  ArmModel m = test::make_test_arm(3);
  ArmKinematics kin;
  kin.configure(m);
  TemplateRenderer tr;
  tr.configure(m, TemplateParams{});
  const double q[3] = {0.0, 0.3, -0.6};
  const double L[2] = {0.4, 0.32};
  kin.update(q, L);
  tr.render(kin, q, L);
  int visible = 0;
  for (int f = 0; f < m.feature_count(); ++f) {
    const FeatureModel& fm = m.features[static_cast<std::size_t>(f)];
    const FeatureView& v = tr.view(f);
    ASSERT_TRUE(v.on_screen) << f;
    // Side-on, the camera sees the link faces whose normal is +y in the link frame (towards -x in
    // the world), never the ones facing away.
    if (fm.normal.y() < -0.5) {
      EXPECT_FALSE(v.visible) << f;
    }
    if (fm.normal.y() > 0.5) {
      EXPECT_TRUE(v.visible) << f;
      // The template shows the arm: most of it is masked in and it is textured.
      const float* mask = tr.mask_of(f);
      const float* tpl = tr.template_of(f);
      double on = 0, mean = 0, var = 0;
      for (int i = 0; i < 121; ++i) on += mask[i];
      for (int i = 0; i < 121; ++i) mean += mask[i] * tpl[i] / on;
      for (int i = 0; i < 121; ++i) var += mask[i] * (tpl[i] - mean) * (tpl[i] - mean) / on;
      EXPECT_GT(on, 50.0) << f;
      EXPECT_GT(std::sqrt(var), 5.0) << f;
    }
    visible += v.visible;
  }
  EXPECT_GE(visible, 8);
  // Swing the arm out of the picture: its features are skipped, not measured against nothing.
  m.T_world_base.translation().y() = 3.0;
  ArmKinematics kin2;
  kin2.configure(m);
  TemplateRenderer tr2;
  tr2.configure(m, TemplateParams{});
  kin2.update(q, L);
  tr2.render(kin2, q, L);
  for (int f = 0; f < m.feature_count(); ++f) {
    EXPECT_FALSE(tr2.view(f).on_screen);
    EXPECT_FALSE(tr2.view(f).visible);
  }
}

TEST(TemplateRenderer, AFeatureBehindAnotherLinkIsNotMeasured) {
  // The upper arm points away from the camera and the forearm folds back down along it (the yaw
  // turns the arm's plane edge-on to the camera), so in the image the links overlap.
  const ArmModel m = test::make_test_arm(3);
  ArticulatedTracker tracker;
  tracker.configure(m, TrackerParams{});
  const double q[3] = {-80 * kDeg, 20 * kDeg, -150 * kDeg};
  const double L[2] = {0.4, 0.32};
  test::SyntheticView view(m);
  const auto& img = view.render(q, L);
  tracker.reset(q, L, 0);
  tracker.step(img.data(), m.camera.width, 66'000'000);
  int hidden = 0;
  const auto obs = tracker.observations();
  ArmKinematics kin;
  kin.configure(m);
  kin.update(q, L);
  const auto& ids = tracker.templates().renderer().object_id();
  for (int f = 0; f < m.feature_count(); ++f) {
    const FeatureObservation& o = obs[static_cast<std::size_t>(f)];
    if (!o.self_occluded) continue;
    ++hidden;
    EXPECT_FALSE(o.visible);
    EXPECT_FALSE(o.measured) << "feature " << f << " is hidden by the arm and must not be searched for";
    EXPECT_FALSE(o.used);
  }
  // Some hidden features are covered by the other link (ids in the tracker's render: 1 + link).
  int behind_other_link = 0;
  for (int f = 0; f < m.feature_count(); ++f) {
    const FeatureObservation& o = obs[static_cast<std::size_t>(f)];
    if (!o.self_occluded) continue;
    const FeatureView& v = tracker.templates().view(f);
    const std::uint32_t id = ids[static_cast<std::size_t>(v.cy * m.camera.width + v.cx)];
    const auto own = static_cast<std::uint32_t>(1 + m.features[static_cast<std::size_t>(f)].link);
    if (id != 0 && id != own) ++behind_other_link;
  }
  EXPECT_GT(hidden, 0);
  EXPECT_GT(behind_other_link, 0);
  EXPECT_GT(tracker.estimate().used, 0);
}

TEST(SsdSearch, FindsASubPixelShiftAndAFlatSurfaceInflatesTheCovariance) {
  const ArmModel m = test::make_test_arm(3);
  test::SyntheticView view(m);
  ArmKinematics kin;
  kin.configure(m);
  TemplateRenderer tr;
  tr.configure(m, TemplateParams{});
  const double q[3] = {0.0, 0.3, -0.6};
  const double L[2] = {0.4, 0.32};
  kin.update(q, L);
  tr.render(kin, q, L);
  // The image: the arm turned a little about its base, so every feature moved.
  const double q_img[3] = {0.0, 0.3 + 1.0 * kDeg, -0.6};
  const auto img = view.render(q_img, L);
  ArmKinematics kin_img;
  kin_img.configure(m);
  kin_img.update(q_img, L);
  SsdSearch ssd;
  ssd.configure(SsdParams{});
  int checked = 0;
  double err2 = 0;
  Eigen::Matrix2d textured_cov = Eigen::Matrix2d::Zero();
  int textured_feature = -1;
  for (int f = 0; f < m.feature_count(); ++f) {
    if (!tr.view(f).visible) continue;
    const FeatureView& v = tr.view(f);
    const SsdMatch r = ssd.search(tr.template_of(f), tr.mask_of(f), img.data(), 640, 480, 640, v.cx, v.cy, 19);
    ASSERT_TRUE(r.found) << f;
    Eigen::Vector2d truth;
    render::CameraModel(m.camera).project(m.T_world_cam.inverse() * kin_img.feature_world(f), truth);
    err2 += (v.pixel + r.displacement - truth).squaredNorm();
    ++checked;
    EXPECT_FALSE(r.occluded) << f << " residual " << r.residual_ratio << " low " << r.low_fraction;
    if (textured_feature < 0) {
      textured_feature = f;
      textured_cov = r.covariance;
    }
  }
  ASSERT_GT(checked, 5);
  EXPECT_LT(std::sqrt(err2 / checked), 0.5);  // px RMS
  // The same template on a flat grey image: a flat surface, flagged, much larger covariance.
  std::vector<std::uint8_t> flat(640 * 480, 120);
  const FeatureView& v = tr.view(textured_feature);
  const SsdMatch r = ssd.search(tr.template_of(textured_feature), tr.mask_of(textured_feature), flat.data(), 640, 480, 640,
                                v.cx, v.cy, 19);
  if (r.found) {
    EXPECT_TRUE(r.occluded);
    EXPECT_TRUE(r.flat);
    EXPECT_GT(r.covariance.trace(), 50.0 * textured_cov.trace());
  }
}

TEST(SsdSearch, AnOccluderInFrontGivesAHighMinimumAndIsDownWeighted) {
  const ArmModel m = test::make_test_arm(3);
  test::SyntheticView view(m);
  ArticulatedTracker tracker;
  tracker.configure(m, TrackerParams{});
  const double q[3] = {0.0, 0.3, -0.6};
  const double L[2] = {0.4, 0.32};
  tracker.reset(q, L, 0);
  // A crate in front of the upper arm: its features are found "occluded", the rest still used.
  const auto& img = view.render(q, L, 0.25);
  tracker.step(img.data(), 640, 66'000'000);
  const ArmEstimate& e = tracker.estimate();
  EXPECT_GT(e.occluded, 0);
  for (const FeatureObservation& o : tracker.observations())
    if (o.measured && o.occluded) {
      EXPECT_GT(o.covariance.trace(), 100.0);
    }
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(e.q_rad[static_cast<std::size_t>(j)], q[j], 1.5 * kDeg);
}

// A rendered sequence of the arm moving; returns the RMS joint error over frames after `settle`.
struct SequenceResult {
  double rms_deg = 0, max_deg = 0;
  double within_3sigma = 0;
  double length_error_fraction[2] = {0, 0};
  std::uint64_t allocations_after_warmup = 0;
};

SequenceResult run_sequence(ArmModel model, const double* L_true, const double* q_offset, int frames, int settle) {
  test::SyntheticView view(model);
  ArticulatedTracker tracker;
  tracker.configure(model, TrackerParams{});
  auto q_at = [](double t, double* q) {
    q[0] = 0.5 * std::sin(2 * M_PI * t / 9.0);
    q[1] = 0.6 + 0.5 * std::sin(2 * M_PI * t / 5.0 + 0.5);
    q[2] = -1.0 + 0.7 * std::sin(2 * M_PI * t / 3.7 + 1.5);
  };
  double q0[3];
  q_at(0, q0);
  for (int j = 0; j < 3; ++j) q0[j] += q_offset[j];
  tracker.reset(q0, nullptr, 0);
  SequenceResult r;
  double se = 0;
  int n = 0, inside = 0;
  for (int k = 1; k <= frames; ++k) {
    const double t = k / 15.0;
    double q[3];
    q_at(t, q);
    const auto& img = view.render(q, L_true, 1e9, static_cast<std::uint64_t>(k));
    const std::uint64_t before = runtime::thread_allocations();
    const ArmEstimate& e = tracker.step(img.data(), 640, static_cast<std::int64_t>(t * 1e9));
    if (k > 10) r.allocations_after_warmup += runtime::thread_allocations() - before;
    if (k <= settle) continue;
    bool all = true;
    for (int j = 0; j < 3; ++j) {
      const double d = (e.q_rad[static_cast<std::size_t>(j)] - q[j]) / kDeg;
      se += d * d;
      r.max_deg = std::max(r.max_deg, std::abs(d));
      all = all && std::abs(d) * kDeg <= 3 * e.q_sigma_rad[static_cast<std::size_t>(j)];
    }
    inside += all;
    ++n;
  }
  const ArmEstimate& e = tracker.estimate();
  for (int l = 0; l < 2; ++l) r.length_error_fraction[l] = std::abs(e.length_m[static_cast<std::size_t>(l)] - L_true[l]) / L_true[l];
  r.rms_deg = std::sqrt(se / (3 * std::max(1, n)));
  r.within_3sigma = static_cast<double>(inside) / std::max(1, n);
  return r;
}

TEST(ArticulatedTracker, FollowsAMovingArmWithoutAllocating) {
  const ArmModel m = test::make_test_arm(3);
  const double L[2] = {0.4, 0.32};
  const double offset[3] = {0, 0, 0};
  const SequenceResult r = run_sequence(m, L, offset, 90, 0);
  EXPECT_LT(r.rms_deg, 1.0);
  EXPECT_LT(r.max_deg, 3.0);
  EXPECT_GT(r.within_3sigma, 0.9);
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  EXPECT_EQ(r.allocations_after_warmup, 0u);
}

TEST(ArticulatedTracker, EstimatesUnknownLinkLengthsFromAWrongStart) {
  ArmModel m = test::make_test_arm(3);
  const double L_true[2] = {0.4, 0.32};
  for (LinkModel& l : m.links) {
    l.length_known = false;
    l.length_m *= 1.2;  // the model's lengths 20 % long
  }
  const double offset[3] = {4 * kDeg, -4 * kDeg, 4 * kDeg};
  const SequenceResult r = run_sequence(m, L_true, offset, 150, 60);
  EXPECT_LT(r.length_error_fraction[0], 0.03);
  EXPECT_LT(r.length_error_fraction[1], 0.03);
  EXPECT_LT(r.rms_deg, 2.0);
}

}  // namespace
}  // namespace robot::articulated
