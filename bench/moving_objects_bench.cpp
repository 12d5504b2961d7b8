// The moving-object pipeline per 320 x 240 stereo frame (ego-motion homography, motion mask,
// particle filter, stereo fix; target 4 ms on one core), and the homography estimation beside
// OpenCV's findHomography (RANSAC) on the same matches (30 % of them on a mover).
#include <benchmark/benchmark.h>

#include <vector>

#include <opencv2/calib3d.hpp>

#include "estimation/moving_objects/corridor_ranger.hpp"
#include "estimation/moving_objects/moving_object_tracker.hpp"
#include "estimation/moving_objects/sampling.hpp"
#include "estimation/moving_objects/test/synthetic_images.hpp"

namespace mo = robot::moving_objects;

namespace {

Eigen::Matrix3d pan(double dx, double dy) {
  Eigen::Matrix3d H;
  H << 1, 0, dx, 0, 1, dy, 0, 0, 1;
  return H;
}

// A panning camera over a textured wall with a dark walker, and a right image at disparity 8.
struct Frames {
  std::vector<mo::test::Grey> left;
  mo::test::Grey right{320, 240};
  Frames() {
    for (int k = 0; k < 60; ++k) {
      left.emplace_back(320, 240);
      mo::test::render_plane(left.back(), pan(-1.5 * k, 0.2 * k), 3, 1.5, k);
      mo::test::paste_rect(left.back(), 60 + static_cast<int>(1.5 * k), 70, 44, 90, 50, 0, 0, 0.55);
    }
    mo::test::render_plane(right, pan(-8, 0), 3, 1.5, 99);
  }
};

const Frames& frames() {
  static const Frames f;
  return f;
}

void BM_MovingObjectPipelinePerFrame(benchmark::State& state) {
  const Frames& f = frames();
  mo::MovingObjectTracker t;
  t.configure(320, 240, {260, 260, 160, 120, 0.12}, {});
  std::size_t k = 0;
  std::int64_t ts = 0;
  for (auto _ : state) {
    const auto& o = t.step(ts, f.left[k % f.left.size()].data(), f.right.data(), 320);
    benchmark::DoNotOptimize(o.track.window.cx);
    ts += 80'000'000;
    if (++k % f.left.size() == 0) t.reset();  // the sequence starts again: so does the tracker
  }
}
BENCHMARK(BM_MovingObjectPipelinePerFrame)->Unit(benchmark::kMillisecond);

// The corridor ranger the person-following pipeline runs on every pair for the obstacle stop (a
// level camera 1 m up; the wall at disparity 8 fills the view).
void BM_CorridorRangerPerFrame(benchmark::State& state) {
  const Frames& f = frames();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.2, 0, 1.0);
  mo::CorridorRanger r;
  r.configure(320, 240, {260, 260, 160, 120, 0.12}, T, {});
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.range(f.left[k++ % f.left.size()].data(), f.right.data(), 320).matched);
}
BENCHMARK(BM_CorridorRangerPerFrame)->Unit(benchmark::kMillisecond);

struct Matches {
  std::vector<mo::Point2f> a, b;
  std::vector<cv::Point2f> ca, cb;
  Matches() {
    mo::SeededRng rng(3);
    Eigen::Matrix3d H = mo::test::camera_rotation_homography(260, 160, 120, 0.03, -0.01, 0.005);
    for (int i = 0; i < 200; ++i) {
      mo::Point2f p{static_cast<float>(10 + 300 * rng.uniform()), static_cast<float>(10 + 220 * rng.uniform())};
      Eigen::Vector2d q = (H * Eigen::Vector3d(p.x, p.y, 1)).hnormalized();
      if (i < 60) q += Eigen::Vector2d(6 + 4 * rng.uniform(), 1 + 2 * rng.uniform());
      q += Eigen::Vector2d(0.3 * rng.normal(), 0.3 * rng.normal());
      a.push_back(p);
      b.push_back({static_cast<float>(q.x()), static_cast<float>(q.y())});
      ca.emplace_back(p.x, p.y);
      cb.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    }
  }
};

void homography(benchmark::State& state, mo::RobustMethod m) {
  static const Matches mt;
  mo::RobustMotionEstimator e;
  mo::RobustMotionParams p;
  p.method = m;
  e.configure(p, 200);
  for (auto _ : state) {
    e.reset();
    benchmark::DoNotOptimize(e.estimate(mt.a, mt.b).H(0, 0));
  }
}
void BM_HomographyTwoPass(benchmark::State& s) { homography(s, mo::RobustMethod::TwoPass); }
void BM_HomographyRansac(benchmark::State& s) { homography(s, mo::RobustMethod::Ransac); }
void BM_HomographyLmeds(benchmark::State& s) { homography(s, mo::RobustMethod::Lmeds); }
void BM_OpenCvFindHomographyRansac(benchmark::State& state) {
  static const Matches mt;
  for (auto _ : state) benchmark::DoNotOptimize(cv::findHomography(mt.ca, mt.cb, cv::RANSAC, 1.5).at<double>(0, 0));
}
BENCHMARK(BM_HomographyTwoPass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HomographyRansac)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HomographyLmeds)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvFindHomographyRansac)->Unit(benchmark::kMicrosecond);

}  // namespace
