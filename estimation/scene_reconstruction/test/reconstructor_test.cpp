// The whole reconstruction on a rendered drive down a corridor, the camera rocking by up to a
// degree that the odometry does not see: the hybrid's initial 3D error is well under the
// constant-depth baseline's, the filters bring it to a few centimetres, the roll/pitch correction
// matters, and step() allocates nothing after warm-up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/scene_reconstruction/scene_reconstructor.hpp"
#include "estimation/scene_reconstruction/test/synthetic_corridor.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::scene {
namespace {

using test::base_at;

struct DriveRun {
  std::vector<double> err_sum, err_n;  // by filter iteration
  // The same in the frame's own camera (the estimate through the estimated camera, the truth through
  // the true one): what a drifting odometry does not move.
  std::vector<double> cam_err_sum, cam_err_n;
  double cam_mean(int i) const {
    return cam_err_n[static_cast<std::size_t>(i)] > 0 ? cam_err_sum[static_cast<std::size_t>(i)] / cam_err_n[static_cast<std::size_t>(i)] : NAN;
  }
  double mean(int i) const { return err_n[static_cast<std::size_t>(i)] > 0 ? err_sum[static_cast<std::size_t>(i)] / err_n[static_cast<std::size_t>(i)] : NAN; }
  int tracked_last = 0;
  std::uint64_t allocations_after_warmup = 0;
  // Tracked positions against the true projections of the points the features were born on.
  double track_err_sum = 0;
  std::uint64_t track_n = 0, track_far = 0;  // far: more than 2 px off (a neighbouring corner)
};

// The body rocks once it drives (it starts at rest, level): up to 0.7 degrees of roll, 0.9 of pitch.
double ramp(int i) { return std::min(1.0, i / 10.0); }
double roll_at(int i) { return ramp(i) * 0.012 * std::sin(0.9 * i); }
double pitch_at(int i) { return ramp(i) * 0.015 * std::sin(1.7 * i + 0.5); }

// The corridor drive both tests render: the camera, the renderer and the scene.
struct CorridorDrive {
  render::CameraIntrinsics k = test::corridor_intrinsics();
  render::Renderer r;
  render::Scene s = test::corridor_scene();
  Eigen::Isometry3d T_bo = test::corridor_base_to_optical();
  CorridorDrive() { r.configure(k); }
};

// odom_yaw_per_frame: the odometry's heading runs off by this much a frame (a wheel smaller than
// the other), the odometry's trajectory turning with it about the start.
DriveRun drive(DepthInit init, bool correct_attitude, bool vibrate, int frames = 60, bool drop_unrefined = true,
               double odom_yaw_per_frame = 0, bool estimate_yaw = true) {
  CorridorDrive d;
  ReconstructionParams p;
  p.attitude.estimate_yaw = estimate_yaw;
  p.drop_unrefined = drop_unrefined;
  p.init = init;
  p.correct_attitude = correct_attitude;
  // Uncorrected, the poses are a degree off: the filter needs its measurements at 1 px, not at the
  // 0.2 px the refined tracks are good to, or it refuses them all.
  if (!correct_attitude) p.ekf.pixel_sigma = 1.0;
  SceneReconstructor rec;
  rec.configure(p, d.k, d.T_bo);
  DriveRun run;
  run.err_sum.assign(21, 0);
  run.err_n.assign(21, 0);
  run.cam_err_sum.assign(21, 0);
  run.cam_err_n.assign(21, 0);
  std::map<std::uint32_t, Eigen::Vector3d> truth;
  std::vector<std::uint8_t> img;
  for (int i = 0; i < frames; ++i) {
    const Eigen::Isometry3d T_wb = base_at(0.04 * i * ramp(i), 0.002 * i, 0.001 * i);
    const Eigen::Isometry3d T_true = camera_pose(T_wb, vibrate ? roll_at(i) : 0, vibrate ? pitch_at(i) : 0, d.T_bo);
    test::render_grey(d.r, d.s, T_true, img, static_cast<std::uint64_t>(i + 1));
    const std::vector<float> depth = d.r.depth_z_m();
    Eigen::Isometry3d T_odom = Eigen::Isometry3d::Identity();
    T_odom.linear() = Eigen::AngleAxisd(odom_yaw_per_frame * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_odom = T_odom * T_wb;
    FrameInput in{i * 66'666'667LL, img.data(), d.k.width, T_odom};
    const std::uint64_t before = runtime::thread_allocations();
    const FrameResult fr = rec.step(in);
    if (i >= 20) run.allocations_after_warmup += runtime::thread_allocations() - before;
    run.tracked_last = fr.tracked;
    for (const SceneFeature& f : rec.features()) {
      if (f.state == FeatureState::Free) continue;
      if (f.born_this_frame) {
        const int u = static_cast<int>(f.born_px.x()), v = static_cast<int>(f.born_px.y());
        const double z = depth[static_cast<std::size_t>(v * d.k.width + u)];
        if (std::isfinite(z) && z < 5.0) truth[f.id] = T_true * (rec.rig().ray(f.born_px.cast<double>()) * z);
      }
      auto it = truth.find(f.id);
      if (it != truth.end() && f.updated_this_frame) {
        Eigen::Vector2d px;
        if (rec.rig().project(it->second, T_true, px)) {
          const double e = (f.px.cast<double>() - px).norm();
          run.track_err_sum += e;
          ++run.track_n;
          run.track_far += e > 2.0 ? 1 : 0;
        }
      }
      if (it == truth.end() || !(f.born_this_frame || f.updated_this_frame) || f.updates > 20) continue;
      run.err_sum[static_cast<std::size_t>(f.updates)] += (f.ekf.position() - it->second).norm();
      run.err_n[static_cast<std::size_t>(f.updates)] += 1;
      run.cam_err_sum[static_cast<std::size_t>(f.updates)] +=
          (fr.T_world_cam.inverse() * f.ekf.position() - T_true.inverse() * it->second).norm();
      run.cam_err_n[static_cast<std::size_t>(f.updates)] += 1;
    }
  }
  return run;
}

TEST(SceneReconstructor, HybridBeatsTheConstantDepthBaselineAndConverges) {
  const DriveRun hybrid = drive(DepthInit::MultiBaseline, true, true);
  const DriveRun constant = drive(DepthInit::ConstantDepth, true, true);
  const DriveRun ground = drive(DepthInit::GroundPlane, true, true);
  for (int i : {0, 1, 2, 5, 10, 15, 20})
    std::printf("iteration %2d: hybrid %.3f m (%g), constant %.3f m, ground plane %.3f m\n", i, hybrid.mean(i),
                hybrid.err_n[static_cast<std::size_t>(i)], constant.mean(i), ground.mean(i));
  EXPECT_GT(hybrid.err_n[10], 100);
  EXPECT_LE(hybrid.mean(0), 0.5 * constant.mean(0));
  // On this short synthetic drive (60 frames, the camera rocking from the start) the survivors of ten
  // updates are mostly far points near the focus of expansion: a few centimetres, as the baselines.
  EXPECT_LT(hybrid.mean(10), 0.08);
  EXPECT_LT(hybrid.mean(2), 0.5 * constant.mean(2));
  EXPECT_GT(hybrid.tracked_last, 100);
}

TEST(SceneReconstructor, RollPitchCorrectionReducesTheErrorUnderVibration) {
  const DriveRun corrected = drive(DepthInit::MultiBaseline, true, true);
  const DriveRun raw = drive(DepthInit::MultiBaseline, false, true);
  std::printf("iteration 10: corrected %.3f m, uncorrected %.3f m\n", corrected.mean(10), raw.mean(10));
  EXPECT_LT(corrected.mean(10), 0.8 * raw.mean(10));
}

TEST(SceneReconstructor, MatchesWhoseRefinementFailsAreDroppedNotUsedAtTheCornersPixel) {
  // A refinement that finds no fit within 1.5 px of the matched corner means the corner is a
  // neighbour of the feature's (or an edge): kept at its whole pixel, it is a track a pixel or more
  // off. This drive rocks the camera by up to 0.6 degrees a frame (harder than the corridor
  // scenario, where `robot reconstruct` measures 0.45 px kept against 0.23 px dropped), so many
  // tracks are off either way; the dropped ones are the worst.
  const DriveRun dropped = drive(DepthInit::MultiBaseline, true, true);
  const DriveRun kept = drive(DepthInit::MultiBaseline, true, true, 60, false);
  const auto mean = [](const DriveRun& r) { return r.track_err_sum / static_cast<double>(std::max<std::uint64_t>(1, r.track_n)); };
  const auto far = [](const DriveRun& r) { return static_cast<double>(r.track_far) / static_cast<double>(std::max<std::uint64_t>(1, r.track_n)); };
  std::printf("tracking error: dropped %.3f px (%.1f %% over 2 px, %llu tracks), kept %.3f px (%.1f %%, %llu)\n", mean(dropped),
              100 * far(dropped), static_cast<unsigned long long>(dropped.track_n), mean(kept), 100 * far(kept),
              static_cast<unsigned long long>(kept.track_n));
  ASSERT_GT(dropped.track_n, 1000u);
  EXPECT_LT(mean(dropped), 0.95 * mean(kept));
  EXPECT_LT(far(dropped), 0.9 * far(kept));
}

TEST(SceneReconstructor, TheImagesCorrectTheOdometrysHeadingDrift) {
  // 0.86 degrees a second of heading drift (seed 1's base in the corridor scenario): taken as it
  // is, a feature seen over a second and a half is mapped from cameras that turn by more than a
  // degree it never saw; the heading increment estimated with roll and pitch takes it out.
  const DriveRun corrected = drive(DepthInit::MultiBaseline, true, true, 60, true, 0.001, true);
  const DriveRun raw = drive(DepthInit::MultiBaseline, true, true, 60, true, 0.001, false);
  const DriveRun exact = drive(DepthInit::MultiBaseline, true, true);
  std::printf("iteration 10, in the camera: heading corrected %.3f m, uncorrected %.3f m, exact odometry %.3f m\n",
              corrected.cam_mean(10), raw.cam_mean(10), exact.cam_mean(10));
  EXPECT_LT(corrected.cam_mean(10), 0.7 * raw.cam_mean(10));
  EXPECT_LT(corrected.cam_mean(10), 2.0 * exact.cam_mean(10));  // the first frames are at rest: no correction
}

TEST(SceneReconstructor, StepAllocatesNothingAfterWarmUp) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const DriveRun run = drive(DepthInit::MultiBaseline, true, true, 30);
  EXPECT_EQ(run.allocations_after_warmup, 0u);
}

// The parallax at the moment each feature is handed to the map (degrees), on the same drive.
std::vector<double> parallax_when_mapped(double min_parallax_deg, int frames = 40) {
  CorridorDrive d;
  ReconstructionParams p;
  p.map_min_parallax_deg = min_parallax_deg;
  SceneReconstructor rec;
  rec.configure(p, d.k, d.T_bo);
  std::vector<double> out;
  std::vector<std::uint8_t> img;
  for (int i = 0; i < frames; ++i) {
    const Eigen::Isometry3d T_wb = base_at(0.04 * i * ramp(i), 0.002 * i, 0.001 * i);
    test::render_grey(d.r, d.s, camera_pose(T_wb, roll_at(i), pitch_at(i), d.T_bo), img, static_cast<std::uint64_t>(i + 1));
    const FrameResult fr = rec.step({i * 66'666'667LL, img.data(), d.k.width, T_wb});
    for (std::int32_t idx : rec.newly_converged()) {
      const SceneFeature& f = rec.features()[static_cast<std::size_t>(idx)];
      const Eigen::Vector3d a = f.born_cam_m - f.ekf.position(), b = fr.T_world_cam.translation() - f.ekf.position();
      out.push_back(std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI);
    }
  }
  return out;
}

// A feature goes to the map only once its first and current views are map_min_parallax_deg apart:
// without the test, features converge (by their covariance) from shorter baselines.
TEST(SceneReconstructor, FeaturesGoToTheMapOnlyUnderTheMinimumParallax) {
  const std::vector<double> free = parallax_when_mapped(0), gated = parallax_when_mapped(5);
  const auto below = [](const std::vector<double>& v) { return std::count_if(v.begin(), v.end(), [](double a) { return a < 5.0; }); };
  std::printf("mapped: %zu without the parallax test (%td under 5 deg), %zu with it\n", free.size(), below(free), gated.size());
  EXPECT_GT(below(free), 10);
  EXPECT_GT(gated.size(), 30u);
  EXPECT_EQ(below(gated), 0);
}

}  // namespace
}  // namespace robot::scene
