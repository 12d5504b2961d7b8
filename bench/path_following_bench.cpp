// Visual teach and repeat per 320 x 240 frame: the repeat step (tracking with point transfer,
// pose, switching; target 10 ms) on frames rendered down a textured corridor beside the taught
// path, and the teach step; the differential tracker per point (5 parameters: translation, scale,
// gain, bias) beside OpenCV's pyramidal LK (translation only) on the same points and images,
// both with a 15 x 15 window on 3 levels.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <opencv2/video/tracking.hpp>

#include "estimation/path_following/map_builder.hpp"
#include "estimation/path_following/route_follower.hpp"
#include "estimation/path_following/test/synthetic_texture.hpp"
#include "estimation/path_following/test/rendered_corridor.hpp"
#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/renderer.hpp"
#include "estimation/render/scene.hpp"

namespace pf = robot::path_following;
namespace render = robot::render;

namespace {

constexpr int kW = 320, kH = 240;


// The taught frames (on the path) and the repeat's (0.3 m beside it, turned, dimmer), and the map.
struct Route {
  pf::PinholeCamera cam;
  std::vector<std::vector<std::uint8_t>> teach, repeat;
  pf::KeyImageMap map;
  Route() {
    const render::Scene scene = pf::test::rendered_corridor(false);
    const render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(kW, kH, 70 * M_PI / 180);
    cam = {k.width, k.height, k.fx, k.fy, k.cx, k.cy};
    render::Renderer r;
    r.configure(k);
    for (int i = 0; i < 150; ++i) {
      teach.emplace_back(static_cast<std::size_t>(kW * kH));
      r.render(scene, {}, pf::test::corridor_camera_at(i * 0.08, 0, 0));
      r.to_grey(teach.back().data(), kW, 1.0F, 0.0F, 1.5F, static_cast<std::uint64_t>(i));
      repeat.emplace_back(static_cast<std::size_t>(kW * kH));
      r.render(scene, {}, pf::test::corridor_camera_at(i * 0.08 + 0.02, 0.3, 0.03));
      r.to_grey(repeat.back().data(), kW, 0.8F, 15.0F, 1.5F, static_cast<std::uint64_t>(1000 + i));
    }
    pf::MapBuilder b;
    b.configure(cam, pf::TeachParams{});
    for (std::size_t i = 0; i < teach.size(); ++i) b.step(teach[i].data(), kW, static_cast<std::int64_t>(i), 0);
    b.finish();
    map = b.map();
  }
};

const Route& route() {
  static const Route r;
  return r;
}

void BM_RepeatStepPerFrame(benchmark::State& state) {
  const Route& r = route();
  pf::RouteFollower f;
  f.configure(r.map, pf::RepeatParams{});
  std::size_t i = 0;
  int tracked = 0;
  for (auto _ : state) {
    const pf::RepeatOutput& o = f.step(r.repeat[i].data(), kW);
    tracked += o.tracked_points;
    benchmark::DoNotOptimize(o.progress);
    if (++i == r.repeat.size() - 15) {  // the route's end: from the start again
      i = 0;
      f.reset();
    }
  }
  state.counters["tracked_points"] = benchmark::Counter(static_cast<double>(tracked), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RepeatStepPerFrame)->Unit(benchmark::kMillisecond);

void BM_TeachStepPerFrame(benchmark::State& state) {
  const Route& r = route();
  pf::MapBuilder b;
  pf::TeachParams p;
  p.max_key_images = 64;
  b.configure(r.cam, p);
  std::size_t i = 0;
  for (auto _ : state) {
    b.step(r.teach[i].data(), kW, static_cast<std::int64_t>(i), 0);
    benchmark::DoNotOptimize(b.tracked_points());
    if (++i == r.teach.size()) {
      i = 0;
      state.PauseTiming();
      b.configure(r.cam, p);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_TeachStepPerFrame)->Unit(benchmark::kMillisecond);

// 200 points on a grid of a textured image and the same image shifted by (3.4, -2.1) px and
// magnified by 1.1 about the centre.
struct TrackerImages {
  std::vector<std::uint8_t> a, b;
  std::vector<cv::Point2f> points;
  TrackerImages() {
    const pf::test::SyntheticTexture tex(11);
    a = pf::test::render(tex, kW, kH, 0, 0, 0, 0, 1.0, 1.0, 0.0, 1.0, 1);
    b = pf::test::render(tex, kW, kH, 160, 120, 163.4, 117.9, 1.1, 1.0, 0.0, 1.0, 2);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 20; ++x) points.emplace_back(40.0F + 12.0F * static_cast<float>(x), 50.0F + 14.0F * static_cast<float>(y));
  }
};

const TrackerImages& tracker_images() {
  static const TrackerImages t;
  return t;
}

void BM_DifferentialTrackerPerPoint(benchmark::State& state) {
  const TrackerImages& im = tracker_images();
  pf::ImagePyramid pa, pb;
  pa.configure(kW, kH, 3);
  pb.configure(kW, kH, 3);
  pa.build(im.a.data(), kW);
  pb.build(im.b.data(), kW);
  pf::DifferentialTracker t;
  t.configure(pf::TrackerParams{});
  std::vector<pf::PatchTemplate> templ(im.points.size());
  for (std::size_t i = 0; i < im.points.size(); ++i) t.make_template(pa, im.points[i].x, im.points[i].y, templ[i]);
  int ok = 0;
  for (auto _ : state)
    for (std::size_t i = 0; i < im.points.size(); ++i) {
      const pf::TrackResult r = t.track(pb, templ[i], {im.points[i].x, im.points[i].y, 1, 1, 0});
      ok += r.ok() ? 1 : 0;
      benchmark::DoNotOptimize(r.warp.x);
    }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(im.points.size()));
  state.counters["us_per_point"] =
      benchmark::Counter(static_cast<double>(im.points.size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["tracked_fraction"] =
      benchmark::Counter(static_cast<double>(ok) / static_cast<double>(im.points.size()), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DifferentialTrackerPerPoint)->Unit(benchmark::kMicrosecond);

// OpenCV's LK on the same points (pyramid built inside, as the differential tracker's is above
// outside the loop: both built once per frame in use; LK's build is included, so its per-point
// figure is an upper bound).
void BM_OpenCvLkPerPoint(benchmark::State& state) {
  const TrackerImages& im = tracker_images();
  const cv::Mat a(kH, kW, CV_8UC1, const_cast<std::uint8_t*>(im.a.data())), b(kH, kW, CV_8UC1, const_cast<std::uint8_t*>(im.b.data()));
  std::vector<cv::Mat> pa, pb;
  cv::buildOpticalFlowPyramid(a, pa, cv::Size(15, 15), 2);
  cv::buildOpticalFlowPyramid(b, pb, cv::Size(15, 15), 2);
  std::vector<cv::Point2f> out;
  std::vector<std::uint8_t> status;
  std::vector<float> err;
  int ok = 0;
  for (auto _ : state) {
    cv::calcOpticalFlowPyrLK(pa, pb, im.points, out, status, err, cv::Size(15, 15), 2);
    for (std::uint8_t s : status) ok += s;
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(im.points.size()));
  state.counters["us_per_point"] =
      benchmark::Counter(static_cast<double>(im.points.size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["tracked_fraction"] =
      benchmark::Counter(static_cast<double>(ok) / static_cast<double>(im.points.size()), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_OpenCvLkPerPoint)->Unit(benchmark::kMicrosecond);

}  // namespace
