// ToF pipeline cost per 176 x 144 frame (issue 5 budget: <= 5 ms on one core), on frames the
// simulator renders for the tof_square scenario, beside the obvious peer: OpenCV's SIFT
// (detectAndCompute, one thread) on the same normalised amplitude images, and OpenCV's
// brute-force matcher with the same ratio test; and, when Debian's Open3D is installed, Open3D's
// RGB-D odometry (hybrid photometric + geometric term) on the same frames, with both methods'
// drift measured against the simulator's true camera poses.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"
#include "estimation/tof_odometry/tof_ego_motion.hpp"
#include "estimation/vision/amplitude_image.hpp"
#include "estimation/vision/descriptor_matcher.hpp"
#include "estimation/vision/sift_detector.hpp"

#if ROBOT_HAVE_OPEN3D
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/odometry/Odometry.h>
#endif

using namespace robot;

namespace {
struct Frames {
  tof::TofIntrinsics k;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  std::vector<std::vector<float>> depth;
  std::vector<std::vector<std::uint16_t>> amp;
  std::vector<vision::ImageF32> normalised;
  std::vector<Eigen::Isometry3d> truth;  // world <- camera optical frame, per frame
  hal::TofFrame frame(std::size_t i, std::int64_t t_ns) {
    hal::TofFrame f;
    f.timestamp_ns = t_ns;
    f.depth_m = {reinterpret_cast<std::uint8_t*>(depth[i].data()), k.width, k.height, k.width * 4, hal::PixelFormat::Float32};
    f.amplitude = {reinterpret_cast<std::uint8_t*>(amp[i].data()), k.width, k.height, k.width * 2, hal::PixelFormat::Mono16};
    return f;
  }
};

// 100 consecutive frames (4 s of the square drive, starting 4 s in: driving and turning).
Frames& frames() {
  static Frames fr = [] {
    Frames out;
    app::RobotConfig cfg = app::load_sim_config("tof_square");
    cfg.tof_odometry = false;  // the benchmark, not robotd's own pipeline, reads the ToF frames
    app::RunOptions opt;
    opt.print_status = false;
    app::RobotSystem sys(cfg, opt);
    sys.start_devices();
    std::atomic<bool> stop{false};
    sys.advance_lockstep(4.0, stop);
    sim::SimTof* tof = sys.sensors().tof();
    {  // frames and poses of the first 4 s are not used: drop them so that the two stay paired
      hal::TofPool::Lease old;
      while (tof->read(old) == hal::Status::Ok) old = hal::TofPool::Lease();
      sim::SensorTruth st;
      while (tof->truth_out().try_pop(st)) {
      }
    }
    const render::CameraIntrinsics ki = tof->intrinsics();
    out.k = {ki.width, ki.height, ki.fx, ki.fy, ki.cx, ki.cy};
    out.mount = tof->spec().mount.base_to_optical();
    const std::size_t n = static_cast<std::size_t>(ki.width * ki.height);
    vision::AmplitudeNormaliser norm;
    norm.configure(ki.width, ki.height);
    for (int step = 0; step < 1000 && out.depth.size() < 100; ++step) {
      sys.advance_lockstep(0.04, stop);
      hal::TofPool::Lease lease;
      while (out.depth.size() < 100 && tof->read(lease) == hal::Status::Ok) {
        const hal::TofFrame& f = lease.meta();
        out.depth.emplace_back(n);
        out.amp.emplace_back(n);
        std::memcpy(out.depth.back().data(), f.depth_m.data, n * sizeof(float));
        std::memcpy(out.amp.back().data(), f.amplitude.data, n * sizeof(std::uint16_t));
        vision::ImageF32 im;
        im.resize(ki.width, ki.height);
        norm.apply(f.amplitude, im);
        out.normalised.push_back(std::move(im));
      }
      sim::SensorTruth st;
      while (tof->truth_out().try_pop(st)) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = Eigen::Vector3d(st.position_m[0], st.position_m[1], st.position_m[2]);
        T.linear() = Eigen::Quaterniond(st.orientation_xyzw[3], st.orientation_xyzw[0], st.orientation_xyzw[1], st.orientation_xyzw[2])
                         .toRotationMatrix();
        if (out.truth.size() < 100) out.truth.push_back(T);
      }
    }
    return out;
  }();
  return fr;
}

// RMS camera position error over the sequence, the estimated chain started at the true first pose.
double camera_ate_m(const Frames& fr, const std::vector<Eigen::Isometry3d>& prev_from_cur) {
  Eigen::Isometry3d T = fr.truth[0];
  double sum2 = 0;
  for (std::size_t i = 1; i < fr.truth.size() && i <= prev_from_cur.size(); ++i) {
    T = T * prev_from_cur[i - 1];
    sum2 += (T.translation() - fr.truth[i].translation()).squaredNorm();
  }
  return std::sqrt(sum2 / static_cast<double>(fr.truth.size() - 1));
}

cv::Mat to_mat8(const vision::ImageF32& im) {
  cv::Mat m(im.height, im.width, CV_8U);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(im.at(x, y) * 255.0F + 0.5F);
  return m;
}
// OpenCV 4.6 SIFT (upsamples the image first, as Lowe's paper does), one thread, with our
// parameters (its contrast threshold is on a 0..255 image with the same division by the layers).
cv::Ptr<cv::SIFT> opencv_sift() {
  cv::setNumThreads(1);
  const tof::TofEgoMotionParams p;
  return cv::SIFT::create(p.sift.max_features, p.sift.scales_per_octave, p.sift.contrast_threshold, p.sift.edge_ratio, p.sift.sigma);
}

// OpenCV's descriptors of the first two frames.
struct OpenCvPair {
  cv::Mat da, db;
};
OpenCvPair opencv_features(Frames& fr) {
  const cv::Ptr<cv::SIFT> sift = opencv_sift();
  std::vector<cv::KeyPoint> ka, kb;
  OpenCvPair out;
  sift->detectAndCompute(to_mat8(fr.normalised[0]), cv::noArray(), ka, out.da);
  sift->detectAndCompute(to_mat8(fr.normalised[1]), cv::noArray(), kb, out.db);
  return out;
}
}  // namespace

// The whole per-frame pipeline: normalise, SIFT, match against the keyframe, lift to 3D, RANSAC.
static void BM_TofPipeline_PerFrame(benchmark::State& state) {
  Frames& fr = frames();
  tof::TofEgoMotion ego;
  ego.configure(fr.k, fr.mount);
  std::size_t i = 0;
  std::int64_t t = 0;
  int valid = 0, total = 0;
  for (auto _ : state) {
    if (i == fr.depth.size()) {  // wrap around: start over, as after a gap
      i = 0;
      ego.reset();
    }
    const tof::TofMotion m = ego.step(fr.frame(i++, t += 40'000'000));
    valid += m.valid() ? 1 : 0;
    total += m.has_previous ? 1 : 0;
    benchmark::DoNotOptimize(m);
  }
  state.counters["valid_share"] = total ? static_cast<double>(valid) / total : 0.0;
  // Drift over the 100 frames (frame to frame, no keyframe carried across runs of the loop above).
  tof::TofEgoMotionParams p;
  p.keyframe_inlier_share = 1.0;  // every frame a keyframe: frame-to-frame, like the peer below
  tof::TofEgoMotion once;
  once.configure(fr.k, fr.mount, p);
  std::vector<Eigen::Isometry3d> chain;
  for (std::size_t k = 0; k < fr.depth.size(); ++k) {
    const tof::TofMotion m = once.step(fr.frame(k, static_cast<std::int64_t>(k + 1) * 40'000'000));
    if (k > 0) chain.push_back(m.valid() ? m.registration.transform : Eigen::Isometry3d::Identity());
  }
  state.counters["ate_m_100_frames"] = camera_ate_m(fr, chain);
}
BENCHMARK(BM_TofPipeline_PerFrame)->Unit(benchmark::kMillisecond);

static void BM_Sift_Ours(benchmark::State& state) {
  Frames& fr = frames();
  vision::SiftDetector d;
  tof::TofEgoMotionParams p;
  d.configure(fr.k.width, fr.k.height, p.sift);
  std::size_t i = 0;
  double features = 0;
  for (auto _ : state) {
    const auto f = d.detect(fr.normalised[i++ % fr.normalised.size()]);
    features += static_cast<double>(f.size());
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["features"] = benchmark::Counter(features, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Sift_Ours)->Unit(benchmark::kMillisecond);

static void BM_Sift_OpenCv(benchmark::State& state) {
  Frames& fr = frames();
  const cv::Ptr<cv::SIFT> sift = opencv_sift();
  std::vector<cv::Mat> mats;
  for (const auto& im : fr.normalised) mats.push_back(to_mat8(im));
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  std::size_t i = 0;
  double features = 0;
  for (auto _ : state) {
    sift->detectAndCompute(mats[i++ % mats.size()], cv::noArray(), kp, desc);
    features += static_cast<double>(kp.size());
    benchmark::DoNotOptimize(desc.data);
  }
  state.counters["features"] = benchmark::Counter(features, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Sift_OpenCv)->Unit(benchmark::kMillisecond);

static void BM_Match_Ours(benchmark::State& state) {
  Frames& fr = frames();
  tof::TofEgoMotionParams p;
  vision::SiftDetector a, b;
  a.configure(fr.k.width, fr.k.height, p.sift);
  b.configure(fr.k.width, fr.k.height, p.sift);
  const auto fa = a.detect(fr.normalised[0]);
  const auto fb = b.detect(fr.normalised[1]);
  vision::DescriptorMatcher m;
  m.configure(1024, 0.6, true);
  for (auto _ : state) benchmark::DoNotOptimize(m.match(fa, fb).size());
  state.counters["features"] = static_cast<double>(fa.size());
}
BENCHMARK(BM_Match_Ours)->Unit(benchmark::kMicrosecond);

static void BM_Match_OpenCvBruteForceKnn(benchmark::State& state) {
  Frames& fr = frames();
  const OpenCvPair cvp = opencv_features(fr);
  const cv::Mat &da = cvp.da, &db = cvp.db;
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  for (auto _ : state) {
    bf.knnMatch(da, db, knn, 2);
    int kept = 0;
    for (const auto& k : knn) kept += k.size() == 2 && k[0].distance < 0.6F * k[1].distance;
    benchmark::DoNotOptimize(kept);
  }
  state.counters["features"] = static_cast<double>(da.rows);
}
BENCHMARK(BM_Match_OpenCvBruteForceKnn)->Unit(benchmark::kMicrosecond);

// Our matcher on OpenCV's descriptors of the same two frames: the same work as the knn above.
static void BM_Match_OursOnOpenCvDescriptors(benchmark::State& state) {
  Frames& fr = frames();
  const OpenCvPair cvp = opencv_features(fr);
  const cv::Mat &da = cvp.da, &db = cvp.db;
  auto convert = [](const cv::Mat& d) {
    std::vector<vision::SiftFeature> f(static_cast<std::size_t>(d.rows));
    for (int r = 0; r < d.rows; ++r)
      for (int c = 0; c < 128; ++c) f[static_cast<std::size_t>(r)].descriptor[static_cast<std::size_t>(c)] = d.at<float>(r, c);
    return f;
  };
  const auto fa = convert(da), fb = convert(db);
  vision::DescriptorMatcher m;
  m.configure(1024, 0.6, /*mutual=*/false);
  for (auto _ : state) benchmark::DoNotOptimize(m.match(fa, fb).size());
  state.counters["features"] = static_cast<double>(fa.size());
}
BENCHMARK(BM_Match_OursOnOpenCvDescriptors)->Unit(benchmark::kMicrosecond);

#if ROBOT_HAVE_OPEN3D
// Open3D 0.16 RGB-D odometry between consecutive frames: the normalised amplitude as intensity,
// the depth in metres (NaN as 0, invalid), default options (3 pyramid levels, 20/10/5 iterations).
static void BM_TofOdometry_Open3dRgbd(benchmark::State& state) {
  Frames& fr = frames();
  using open3d::geometry::Image;
  std::vector<std::shared_ptr<open3d::geometry::RGBDImage>> rgbd;
  for (std::size_t i = 0; i < fr.depth.size(); ++i) {
    Image intensity, depth;
    intensity.Prepare(fr.k.width, fr.k.height, 1, 4);
    depth.Prepare(fr.k.width, fr.k.height, 1, 4);
    float* pi = intensity.PointerAs<float>();
    float* pd = depth.PointerAs<float>();
    for (int j = 0; j < fr.k.width * fr.k.height; ++j) {
      pi[j] = fr.normalised[i].pixels[static_cast<std::size_t>(j)];
      const float z = fr.depth[i][static_cast<std::size_t>(j)];
      pd[j] = std::isfinite(z) ? z : 0.0F;
    }
    rgbd.push_back(std::make_shared<open3d::geometry::RGBDImage>(intensity, depth));
  }
  Eigen::Matrix3d K;
  K << fr.k.fx, 0, fr.k.cx, 0, fr.k.fy, fr.k.cy, 0, 0, 1;
  const open3d::camera::PinholeCameraIntrinsic intrinsic(fr.k.width, fr.k.height, K);
  open3d::pipelines::odometry::OdometryOption option;
  option.depth_max_ = 7.0;
  std::size_t i = 1;
  int ok = 0, runs = 0;
  for (auto _ : state) {
    if (i == rgbd.size()) i = 1;
    // Source = this frame, target = the previous one: the motion maps this frame's points into the previous.
    const auto r = open3d::pipelines::odometry::ComputeRGBDOdometry(*rgbd[i], *rgbd[i - 1], intrinsic, Eigen::Matrix4d::Identity(),
                                                                    open3d::pipelines::odometry::RGBDOdometryJacobianFromHybridTerm(),
                                                                    option);
    ok += std::get<0>(r) ? 1 : 0;
    ++runs;
    ++i;
    benchmark::DoNotOptimize(std::get<1>(r));
  }
  state.counters["success_share"] = runs ? static_cast<double>(ok) / runs : 0.0;
  std::vector<Eigen::Isometry3d> chain;
  for (std::size_t k = 1; k < rgbd.size(); ++k) {
    const auto r = open3d::pipelines::odometry::ComputeRGBDOdometry(*rgbd[k], *rgbd[k - 1], intrinsic, Eigen::Matrix4d::Identity(),
                                                                    open3d::pipelines::odometry::RGBDOdometryJacobianFromHybridTerm(),
                                                                    option);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (std::get<0>(r)) T.matrix() = std::get<1>(r);
    chain.push_back(T);
  }
  state.counters["ate_m_100_frames"] = camera_ate_m(fr, chain);
}
BENCHMARK(BM_TofOdometry_Open3dRgbd)->Unit(benchmark::kMillisecond);
#endif
