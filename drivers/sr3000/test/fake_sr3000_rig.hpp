#pragma once
// A simulated SR3000 plugged into hal_sim's fake libmesasr.so, for the driver's tests: a camera
// 1 m up, looking along +x at two white walls, one at 3 m (left half of the view) and one beyond
// the 7.49 m wrap distance (right half), so that both the plain and the wrapped ranges show.
#include <dlfcn.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "drivers/sr3000/sr3000_camera.hpp"
#include "hal_sim/mesasr_fake/fake_mesasr_binding.hpp"
#include "hal_sim/sensors/sim_tof.hpp"
#include "hal_sim/world/world_builder.hpp"

namespace robot::test {

struct FakeSr3000Rig {
  static constexpr double kNearWall_m = 3.0, kFarWall_m = 9.5;
  sim::WorldSpec spec;
  render::Scene scene;
  std::unique_ptr<sim::Actors> actors;
  sim::FakeMesaCamera camera;
  hal::MonotonicClock clock;
  void* library = nullptr;
  mesasr_fake_plug_t plug = nullptr;
  // The noise-free z depth of the first capture (the camera stands still: it never changes).
  std::vector<float> true_z;
  std::atomic<bool> truth_ready{false};
  // Capture instants, by capture number, and allocations of the acquiring thread at each.
  static constexpr std::size_t kMaxCaptures = 4096;
  std::vector<hal::timestamp_ns> capture_ns = std::vector<hal::timestamp_ns>(kMaxCaptures);
  std::vector<std::uint64_t> capture_allocations = std::vector<std::uint64_t>(kMaxCaptures);
  std::atomic<std::size_t> captures{0};
  std::uint64_t (*allocation_count)() = nullptr;  // set by the allocation test

  FakeSr3000Rig() {
    sim::TextureSpec white;
    white.name = "white";
    white.procedural.size_px = 32;
    white.procedural.mean = 1.0;
    white.procedural.contrast = 0.0;
    white.procedural.speckles = 0;
    spec.textures.push_back(white);
    spec.walls.push_back({{kNearWall_m, 20.0}, {kNearWall_m, 0.0}, 20.0, "white"});
    spec.walls.push_back({{kFarWall_m, 0.0}, {kFarWall_m, -20.0}, 20.0, "white"});
    scene = sim::build_world(spec);
    actors = std::make_unique<sim::Actors>(spec);
    camera.ctx.scene = &scene;
    camera.ctx.actors = actors.get();
    camera.ctx.seed = 7;
    camera.spec.enabled = true;
    camera.spec.mount.z_m = 1.0;
    camera.spec.rate_hz = 50;             // 100 frames in 2 s
    camera.spec.amplitude_at_1m = 60000;  // the far wall still returns ~600
    camera.spec.min_amplitude = 100;      // the sensor's floor, under the driver's threshold
    camera.clock = &clock;
    camera.user = this;
    camera.on_capture = [](void* user, hal::timestamp_ns t, const float* z, int w, int h) {
      auto& rig = *static_cast<FakeSr3000Rig*>(user);
      if (!rig.truth_ready.load(std::memory_order_acquire)) {
        std::memcpy(rig.true_z.data(), z, static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * sizeof(float));
        rig.truth_ready.store(true, std::memory_order_release);
      }
      const std::size_t k = rig.captures.load(std::memory_order_relaxed);
      if (k < kMaxCaptures) {
        rig.capture_ns[k] = t;
        rig.capture_allocations[k] = rig.allocation_count ? rig.allocation_count() : 0;
      }
      rig.captures.store(k + 1, std::memory_order_release);
    };
    true_z.resize(static_cast<std::size_t>(camera.spec.width) * static_cast<std::size_t>(camera.spec.height));
  }
  ~FakeSr3000Rig() {
    if (plug) plug(nullptr);
    if (library) dlclose(library);
  }

  // Opens the fake library by path (the driver will get the same instance) and plugs the camera.
  bool plug_in(std::string& why) {
    library = dlopen(FAKE_MESASR_PATH, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
      why = dlerror();
      return false;
    }
    plug = reinterpret_cast<mesasr_fake_plug_t>(dlsym(library, kMesasrFakePlugSymbol));
    if (!plug) {
      why = "no mesasr_fake_plug in " FAKE_MESASR_PATH;
      return false;
    }
    plug(&camera);
    return true;
  }

  drivers::sr3000::Sr3000Params params() const {
    drivers::sr3000::Sr3000Params p;
    p.library = FAKE_MESASR_PATH;
    p.amplitude_threshold = 300;
    const render::CameraIntrinsics k = camera.spec.intrinsics();
    p.fx = k.fx;
    p.fy = k.fy;
    p.cx = k.cx;
    p.cy = k.cy;
    return p;
  }
};

}  // namespace robot::test
