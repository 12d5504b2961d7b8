// Renderer cost per frame on the shipped worlds, at the sensor resolutions the issue budgets:
// 640 x 480 (mono camera, <= 10 ms) and 176 x 144 (ToF, <= 2 ms), one core.
#include <benchmark/benchmark.h>

#include "app/robotd/sim_config.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/sensors/sim_camera.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/world_builder.hpp"

using namespace robot;

namespace {
struct World {
  app::RobotConfig cfg;
  render::Scene scene;
  std::unique_ptr<sim::Actors> actors;
  std::vector<render::TexturedRect> dynamic;
  explicit World(const char* scenario) : cfg(app::load_sim_config(scenario)), scene(sim::build_world(cfg.world)),
                                          actors(std::make_unique<sim::Actors>(cfg.world)) {
    dynamic.reserve(actors->max_rects());
  }
};

void render_loop(benchmark::State& state, const char* scenario, render::CameraIntrinsics k, const sim::Mount& mount) {
  World w(scenario);
  render::Renderer r;
  r.configure(k, w.scene.rects.size() + w.actors->max_rects());
  r.set_outputs(/*depth=*/true, /*incidence=*/false, /*object_ids=*/false);  // what the simulated camera asks for
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(k.width * k.height));
  double t = 0;
  for (auto _ : state) {
    // The robot drives forward at 0.5 m/s; the frame includes actors, shading, noise.
    sim::BasePose pose{std::fmod(0.5 * t, 3.0), 0.0, 0.0};  // back and forth inside every world
    w.dynamic.clear();
    w.actors->rects_at(t, w.dynamic);
    r.render(w.scene, w.dynamic, sim::world_to_base(pose) * mount.base_to_optical());
    r.to_grey(grey.data(), k.width, 1.0F, 0.0F, 1.5F, static_cast<std::uint64_t>(t * 1000));
    benchmark::DoNotOptimize(grey.data());
    t += 1.0 / 15;
  }
  state.counters["pixels_shaded_per_frame"] = static_cast<double>(r.stats().pixels_shaded);
}
}  // namespace

static void BM_Render_Mono640x480_Corridor(benchmark::State& state) {
  const app::RobotConfig cfg = app::load_sim_config("corridor");
  render_loop(state, "corridor", cfg.sensors.mono.intrinsics(), cfg.sensors.mono.mount);
}
BENCHMARK(BM_Render_Mono640x480_Corridor)->Unit(benchmark::kMillisecond);

static void BM_Render_Mono640x480_Patrol(benchmark::State& state) {
  const app::RobotConfig cfg = app::load_sim_config("patrol");
  render_loop(state, "patrol", cfg.sensors.mono.intrinsics(), cfg.sensors.mono.mount);
}
BENCHMARK(BM_Render_Mono640x480_Patrol)->Unit(benchmark::kMillisecond);

static void BM_Render_Tof176x144_TofSquare(benchmark::State& state) {
  const app::RobotConfig cfg = app::load_sim_config("tof_square");
  render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(176, 144, cfg.sensors.tof.hfov_rad);
  k.fy = 0.5 * 144 / std::tan(0.5 * cfg.sensors.tof.vfov_rad);
  render_loop(state, "tof_square", k, cfg.sensors.tof.mount);
}
BENCHMARK(BM_Render_Tof176x144_TofSquare)->Unit(benchmark::kMillisecond);
