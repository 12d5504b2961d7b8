// Articulated tracking cost per frame (issue budget: <= 5 ms on one core for 3 DOF / 20 features,
// >= 200 Hz) on the `arm` scenario's 3-DOF arm as its camera sees it, and the SSD search of the
// same templates beside OpenCV's matchTemplate (TM_SQDIFF, the peer) on the same windows.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "app/robotd/sim_config.hpp"
#include "estimation/articulated_tracking/articulated_tracker.hpp"
#include "hal_sim/sensors/sensor_mount.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/arm_models.hpp"
#include "hal_sim/world/world_builder.hpp"

using namespace robot;

namespace {
// The arm scenario's frames (arm 0's model with four features per face: 40, about 20 visible).
struct ArmFrames {
  articulated::ArmModel model;
  std::vector<std::vector<std::uint8_t>> images;
  std::vector<std::array<double, 8>> truth;
  static constexpr int kFrames = 45;
  ArmFrames() {
    const app::RobotConfig cfg = app::load_sim_config("arm");
    const render::Scene scene = sim::build_world(cfg.world);
    const sim::Actors actors(cfg.world);
    model = actors.arm_model(0);
    model.features.clear();
    articulated::add_default_features(model, 4);
    model.camera = cfg.sensors.mono.intrinsics();
    model.T_world_cam = sim::world_to_base(cfg.sim.base.start) * cfg.sensors.mono.mount.base_to_optical();
    render::Renderer r;
    r.configure(model.camera, scene.rects.size() + actors.max_rects());
    std::vector<render::TexturedRect> dyn;
    for (int k = 0; k < kFrames; ++k) {
      const double t = 2.0 + k / 15.0;
      dyn.clear();
      actors.rects_at(t, dyn);
      r.render(scene, dyn, model.T_world_cam);
      images.emplace_back(static_cast<std::size_t>(model.camera.width * model.camera.height));
      r.to_grey(images.back().data(), model.camera.width, 1.0F, 0.0F, 1.5F, static_cast<std::uint64_t>(k));
      truth.push_back(actors.arm(0, t).joint_rad);
    }
  }
};
const ArmFrames& frames() {
  static const ArmFrames f;
  return f;
}
}  // namespace

static void BM_ArticulatedTracker_Step_3Dof(benchmark::State& state) {
  const ArmFrames& f = frames();
  articulated::ArticulatedTracker tracker;
  tracker.configure(f.model, articulated::TrackerParams{});
  int k = 0;
  double visible = 0, steps = 0;
  for (auto _ : state) {
    if (k == 0) tracker.reset(f.truth[0].data(), nullptr, 0);
    const articulated::ArmEstimate& e = tracker.step(f.images[static_cast<std::size_t>(k)].data(), f.model.camera.width,
                                                     static_cast<std::int64_t>((k + 1) * 1e9 / 15));
    visible += e.visible;
    steps += 1;
    benchmark::DoNotOptimize(e.q_rad.data());
    k = (k + 1) % ArmFrames::kFrames;
  }
  state.counters["features_visible"] = visible / std::max(1.0, steps);
  state.counters["frames_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArticulatedTracker_Step_3Dof)->Unit(benchmark::kMillisecond);

// The search alone: every visible feature's template in a 39 x 39 window, ours against OpenCV's.
namespace {
struct SearchSetup {
  articulated::ArmKinematics kin;
  articulated::TemplateRenderer tr;
  std::vector<int> visible;
  SearchSetup() {
    const ArmFrames& f = frames();
    kin.configure(f.model);
    tr.configure(f.model, articulated::TemplateParams{});
    double L[articulated::kMaxLinks];
    for (int l = 0; l < f.model.link_count(); ++l) L[l] = f.model.links[static_cast<std::size_t>(l)].length_m;
    kin.update(f.truth[0].data(), L);
    tr.render(kin, f.truth[0].data(), L);
    for (int i = 0; i < f.model.feature_count(); ++i)
      if (tr.view(i).visible) visible.push_back(i);
  }
};
}  // namespace

static void BM_SsdSearch_VisibleFeatures_39x39(benchmark::State& state) {
  const ArmFrames& f = frames();
  SearchSetup s;
  articulated::SsdSearch ssd;
  ssd.configure(articulated::SsdParams{});
  for (auto _ : state)
    for (int i : s.visible) {
      const articulated::FeatureView& v = s.tr.view(i);
      const auto m = ssd.search(s.tr.template_of(i), s.tr.mask_of(i), f.images[0].data(), f.model.camera.width, f.model.camera.height,
                                f.model.camera.width, v.cx, v.cy, 19);
      benchmark::DoNotOptimize(m.displacement.data());
    }
  state.counters["features"] = static_cast<double>(s.visible.size());
}
BENCHMARK(BM_SsdSearch_VisibleFeatures_39x39)->Unit(benchmark::kMillisecond);

static void BM_OpenCV_MatchTemplate_VisibleFeatures_39x39(benchmark::State& state) {
  const ArmFrames& f = frames();
  SearchSetup s;
  const cv::Mat image(f.model.camera.height, f.model.camera.width, CV_8UC1, const_cast<std::uint8_t*>(f.images[0].data()));
  cv::Mat image_f;
  image.convertTo(image_f, CV_32F);
  cv::Mat result;
  for (auto _ : state)
    for (int i : s.visible) {
      const articulated::FeatureView& v = s.tr.view(i);
      // The same masked template and window (OpenCV's masked TM_SQDIFF; no mean removal).
      const cv::Mat tpl(11, 11, CV_32F, const_cast<float*>(s.tr.template_of(i)));
      const cv::Mat mask(11, 11, CV_32F, const_cast<float*>(s.tr.mask_of(i)));
      const cv::Rect win(v.cx - 5 - 19, v.cy - 5 - 19, 11 + 38, 11 + 38);
      cv::matchTemplate(image_f(win), tpl, result, cv::TM_SQDIFF, mask);
      double mn = 0;
      cv::Point at;
      cv::minMaxLoc(result, &mn, nullptr, &at, nullptr);
      benchmark::DoNotOptimize(at);
    }
  state.counters["features"] = static_cast<double>(s.visible.size());
}
BENCHMARK(BM_OpenCV_MatchTemplate_VisibleFeatures_39x39)->Unit(benchmark::kMillisecond);
