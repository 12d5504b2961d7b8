// Scene reconstruction per 640 x 480 frame of the `corridor` scenario's mono camera (rendered once
// at start-up: the scenario's world, camera, mount and noise, a straight drive at 0.4 m/s with the
// body rocking by a degree), FAST capped at 300 corners a frame: the whole pipeline step as robotd
// runs it (target 3 ms: 20 x the published 15 frames/s), with its allocations per frame counted by
// the project's hooks; and the guided matching of the features seen in the last frame beside
// OpenCV's pyramidal Lucas-Kanade (calcOpticalFlowPyrLK, its default 21 x 21 window on 4 levels, as
// `robot reconstruct` runs it) on the same features and frame pairs (target: 3 x faster), timed
// frame by frame in one run and reported as medians and their ratio.
#include <benchmark/benchmark.h>
#include "estimation/scene_reconstruction/essential_matrix.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/video/tracking.hpp>

#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_loop.hpp"
#include "app/robotd/pipelines/scene_reconstruction/test/corridor_drive.hpp"
#include "app/runtime/alloc_counter.hpp"
#include "estimation/scene_reconstruction/scene_reconstructor.hpp"
#include "estimation/vision/subpixel_refine.hpp"

namespace app = robot::app;
namespace hal = robot::hal;
namespace scene = robot::scene;

namespace {

constexpr int kFrames = 180;  // 12 s of the corridor at 15 Hz, ~4.7 m
constexpr int kWarmUp = 20;   // frames before anything is timed: the pool fills, the map starts

const app::test::CorridorDrive& drive() {
  static const app::test::CorridorDrive d = app::test::render_corridor_drive(kFrames);
  return d;
}

scene::ReconstructionParams bench_params(int max_corners = 300) {
  scene::ReconstructionParams p;
  p.fast.max_corners = max_corners;
  p.map_min_updates = 4;  // as robotd's pipeline
  p.map_min_parallax_deg = 7;
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The thread's own CPU time: on a machine shared with other work, wall time also counts the
// time the bench waited for a core.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// robotd's scene reconstruction loop on the drive's frames and wheel readings, recording on (the
// frame copy, the map and the cloud handed to the recorder's pools).
struct Pipeline {
  app::test::PushedFramesCamera camera;
  app::WheelFeedQueue wheels;
  hal::Mailbox<app::ObstacleReport> reports;
  hal::Mailbox<robot::control::ObstacleAhead> ahead;
  hal::ImagePool record_pool, map_pool, cloud_pool;
  std::unique_ptr<app::SceneReconstructionLoop> loop;
  std::size_t next_wheel = 0, next_frame = 0;

  explicit Pipeline(int max_corners) : camera(drive().k.width, drive().k.height) {
    const app::test::CorridorDrive& d = drive();
    camera.configure();
    camera.activate();
    app::SceneLoopParams p;
    p.reconstruction = bench_params(max_corners);
    p.odometry.wheel_radius_m = d.wheel_radius_m;
    p.odometry.wheel_separation_m = d.wheel_separation_m;
    p.grid.min_x_m = -10;
    p.grid.min_y_m = -6;
    p.grid.cols = 600;
    p.grid.rows = 120;
    loop = std::make_unique<app::SceneReconstructionLoop>(camera, d.k, d.base_to_optical, p, wheels, reports);
    loop->set_obstacle_feed(&ahead, 0.3);
    record_pool.configure(8, static_cast<std::size_t>(d.k.width) * static_cast<std::size_t>(d.k.height));
    loop->set_recording_pool(&record_pool);
    map_pool.configure(2, static_cast<std::size_t>(p.grid.cols) * static_cast<std::size_t>(p.grid.rows));
    loop->set_map_feed(&map_pool, 1'000'000'000);
    cloud_pool.configure(2, p.cloud_capacity * sizeof(app::CloudPoint));
    loop->set_cloud_feed(&cloud_pool, 500'000'000);
  }
  bool done() const { return next_frame == drive().frames.size(); }
  std::int64_t feed() {  // the wheel readings up to the next frame, and the frame, as the devices would
    const app::test::CorridorDrive& d = drive();
    const std::int64_t t = d.frame_ns[next_frame];
    while (next_wheel < d.wheels.size() && d.wheels[next_wheel].timestamp_ns <= t) wheels.try_push(d.wheels[next_wheel++]);
    camera.push(d.frames[next_frame].data(), t, static_cast<std::uint32_t>(next_frame));
    ++next_frame;
    return t;
  }
  void drain() {  // the recorder's side
    for (auto l = cloud_pool.acquire_oldest(); l.valid(); l = cloud_pool.acquire_oldest()) {}
    for (auto l = map_pool.acquire_oldest(); l.valid(); l = map_pool.acquire_oldest()) {}
    for (auto l = record_pool.acquire_oldest(); l.valid(); l = record_pool.acquire_oldest()) {}
  }
  void step_untimed() {
    loop->step(feed());
    drain();
  }
};

void BM_ScenePipelinePerFrame(benchmark::State& state) {
  const int corners = static_cast<int>(state.range(0));
  auto pipe = std::make_unique<Pipeline>(corners);
  for (int i = 0; i < kWarmUp; ++i) pipe->step_untimed();
  std::vector<double> ms, cpu_ms;
  ms.reserve(1 << 16);
  cpu_ms.reserve(1 << 16);
  std::uint64_t allocations = 0, frames = 0, tracked = 0;
  for (auto _ : state) {
    if (pipe->done()) {  // the drive's end: from the start again, warmed up again
      state.PauseTiming();
      pipe = std::make_unique<Pipeline>(corners);
      for (int i = 0; i < kWarmUp; ++i) pipe->step_untimed();
      state.ResumeTiming();
    }
    state.PauseTiming();
    const std::int64_t t = pipe->feed();
    state.ResumeTiming();
    const std::uint64_t a0 = robot::runtime::thread_allocations();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    pipe->loop->step(t);
    const double cpu = thread_cpu_ms() - c0, wall = ms_since(t0);
    allocations += robot::runtime::thread_allocations() - a0;  // before the push_backs below
    ms.push_back(wall);
    cpu_ms.push_back(cpu);
    state.PauseTiming();
    pipe->drain();
    app::ObstacleReport o;
    pipe->reports.read(o);
    tracked += static_cast<std::uint64_t>(o.tracked);
    ++frames;
    state.ResumeTiming();
  }
  state.counters["median_ms_per_frame"] = median(ms);
  state.counters["median_cpu_ms_per_frame"] = median(cpu_ms);
  state.counters["tracked_features"] = static_cast<double>(tracked) / static_cast<double>(std::max<std::uint64_t>(1, frames));
  state.counters["allocations_per_frame"] = static_cast<double>(allocations) / static_cast<double>(std::max<std::uint64_t>(1, frames));
  state.counters["allocation_counting"] = robot::runtime::allocation_counting_active() && robot::runtime::malloc_counting_active() ? 1 : 0;
}
// The argument: FAST's cap on corners a frame (300: the figure; 500: robotd's default).
// One pass of the drive after its warm-up per repetition, so that every repetition times the same
// frames (and the counters are the same but for the times).
BENCHMARK(BM_ScenePipelinePerFrame)->Arg(300)->Arg(500)->Iterations(kFrames - kWarmUp)->Unit(benchmark::kMillisecond);

// One frame pair of the drive as the reconstruction matches it: the queries of the features seen
// in the earlier frame (prediction from the estimate, epipolar line from the odometry, their
// windows copied), the later frame's FAST corners, and the same features' positions for LK.
struct MatchPair {
  std::size_t prev = 0, cur = 0;
  std::vector<scene::Patch> patches;
  std::vector<scene::MatchQuery> queries;
  std::vector<scene::MatchCandidate> candidates;
  std::vector<cv::Point2f> from;
};


// The queries as SceneReconstructor::step builds them for a feature seen in the last frame.
struct Matching {
  std::vector<MatchPair> pairs;
  Matching() {
    const app::test::CorridorDrive& d = drive();
    const scene::ReconstructionParams p = bench_params();
    scene::SceneReconstructor rec;
    rec.configure(p, d.k, d.base_to_optical);
    robot::vision::FastDetector fast;
    fast.configure(d.k.width, d.k.height, p.fast);
    const scene::CameraRig& rig = rec.rig();
    scene::FrameResult last;
    for (std::size_t i = 0; i < d.frames.size(); ++i) {
      const Eigen::Isometry3d& T_wb = d.T_world_base[i];  // exact odometry (level: it never sees the rocking)
      if (i >= static_cast<std::size_t>(kWarmUp)) {
        MatchPair m;
        m.prev = i - 1;
        m.cur = i;
        const Eigen::Isometry3d T_pred = scene::camera_pose(T_wb, last.attitude.roll_rad, last.attitude.pitch_rad, rig.base_to_optical);
        const Eigen::Matrix3d E = scene::essential_between(last.T_world_cam, T_pred);
        const robot::filters::PinholeK& K = rig.ideal;
        for (const scene::SceneFeature& f : rec.features()) {
          if (f.state != scene::FeatureState::Active || f.last_seen_frame != last.frame) continue;
          Eigen::Vector2d pred;
          if (!rig.project(f.ekf.position(), T_pred, pred) || pred.x() < 0 || pred.y() < 0 || pred.x() > rig.width() - 1 ||
              pred.y() > rig.height() - 1)
            continue;
          scene::MatchQuery q;
          q.last_px = f.px;
          q.predicted_px = pred.cast<float>();
          const Eigen::Vector3d x1 = rig.ray(f.px.cast<double>());
          const Eigen::Vector3d l = E * x1;
          Eigen::Vector3d lp(l.x() / K.fx, l.y() / K.fy, l.z() - l.x() * K.cx / K.fx - l.y() * K.cy / K.fy);
          q.epipolar_line = lp / std::hypot(lp.x(), lp.y());
          m.queries.push_back(q);
          m.patches.push_back(f.patch);
          m.from.emplace_back(f.px.x(), f.px.y());
        }
        for (std::size_t k = 0; k < m.queries.size(); ++k) m.queries[k].patch = &m.patches[k];
        for (const robot::vision::FastCorner& c : fast.detect(d.frames[i].data(), d.k.width)) {
          const Eigen::Vector2f px(c.x, c.y);
          m.candidates.push_back({px, rig.ideal_from_pixel(px.cast<double>()).cast<float>()});
        }
        pairs.push_back(std::move(m));
      }
      last = rec.step({d.frame_ns[i], d.frames[i].data(), d.k.width, T_wb});
    }
  }
};

const Matching& matching() {
  static const Matching m;
  return m;
}

// The guided matcher's work on a pair: the assignment, then each match refined to sub-pixel
// against the earlier frame (what step() does before the filters see it).
int guided_match(scene::GuidedMatcher& matcher, const MatchPair& m) {
  const app::test::CorridorDrive& d = drive();
  const int w = d.k.width, h = d.k.height;
  const std::span<const std::int32_t> match = matcher.match(m.queries, m.candidates, d.frames[m.cur].data(), w);
  int matched = 0;
  for (std::size_t q = 0; q < match.size(); ++q) {
    if (match[q] < 0) continue;
    Eigen::Vector2f px = m.candidates[static_cast<std::size_t>(match[q])].px;
    robot::vision::refine_translation(d.frames[m.prev].data(), w, d.frames[m.cur].data(), w, w, h, m.queries[q].last_px, px);
    benchmark::DoNotOptimize(px);
    ++matched;
  }
  return matched;
}

// Both on every pair, frame by frame, in one run: the medians (thread CPU time) and their ratio. FAST's detection is
// outside the guided figure (it runs on every frame anyway, for the new features) and inside the
// "with_fast" one; LK builds its pyramids inside the call, as `robot reconstruct` calls it.
void BM_GuidedMatchingBesidePyrLK(benchmark::State& state) {
  // One thread for OpenCV too: the pipeline runs on one, and thread CPU time would miss the work
  // of OpenCV's pool.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Matching& mt = matching();
  const app::test::CorridorDrive& d = drive();
  const scene::ReconstructionParams p = bench_params();
  scene::GuidedMatcher matcher;
  matcher.configure(p.matching, p.pool_capacity, p.fast.max_corners, d.k.width, d.k.height);
  robot::vision::FastDetector fast;
  fast.configure(d.k.width, d.k.height, p.fast);
  std::vector<cv::Point2f> to;
  std::vector<unsigned char> status;
  std::vector<float> err;
  std::vector<double> guided_ms, fast_ms, lk_ms, features;
  std::size_t i = 0;
  std::uint64_t guided_ok = 0, lk_ok = 0, n = 0;
  for (auto _ : state) {
    const MatchPair& m = mt.pairs[i];
    i = (i + 1) % mt.pairs.size();
    const cv::Mat prev(d.k.height, d.k.width, CV_8UC1, const_cast<std::uint8_t*>(d.frames[m.prev].data()));
    const cv::Mat cur(d.k.height, d.k.width, CV_8UC1, const_cast<std::uint8_t*>(d.frames[m.cur].data()));
    double t0 = thread_cpu_ms();
    benchmark::DoNotOptimize(fast.detect(d.frames[m.cur].data(), d.k.width).size());
    const double t1 = thread_cpu_ms();
    guided_ok += static_cast<std::uint64_t>(guided_match(matcher, m));
    const double t2 = thread_cpu_ms();
    if (!m.from.empty()) cv::calcOpticalFlowPyrLK(prev, cur, m.from, to, status, err, cv::Size(21, 21), 3);
    const double t3 = thread_cpu_ms();
    fast_ms.push_back(t1 - t0);
    guided_ms.push_back(t2 - t1);
    lk_ms.push_back(t3 - t2);
    for (std::size_t k = 0; k < m.from.size(); ++k) lk_ok += status[k];
    n += m.from.size();
    features.push_back(static_cast<double>(m.from.size()));
  }
  std::vector<double> with_fast(guided_ms.size());
  for (std::size_t k = 0; k < with_fast.size(); ++k) with_fast[k] = guided_ms[k] + fast_ms[k];
  const double g = median(guided_ms), gf = median(with_fast), lk = median(lk_ms);
  state.counters["features"] = median(features);
  state.counters["guided_ms"] = g;
  state.counters["guided_with_fast_ms"] = gf;
  state.counters["lk_ms"] = lk;
  state.counters["lk_over_guided"] = lk / g;
  state.counters["lk_over_guided_with_fast"] = lk / gf;
  state.counters["guided_matched_fraction"] = static_cast<double>(guided_ok) / static_cast<double>(std::max<std::uint64_t>(1, n));
  state.counters["lk_tracked_fraction"] = static_cast<double>(lk_ok) / static_cast<double>(std::max<std::uint64_t>(1, n));
  cv::setNumThreads(cv_threads);
}
BENCHMARK(BM_GuidedMatchingBesidePyrLK)->Iterations(kFrames - kWarmUp)->Unit(benchmark::kMillisecond);

}  // namespace
