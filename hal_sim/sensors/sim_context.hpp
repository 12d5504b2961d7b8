#pragma once
// What every simulated sensor sees: the static scene, the actors, the lighting, and the seed.
#include <cstdint>
#include <vector>

#include "drivers/hal/time.hpp"
#include "estimation/render/scene.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/lighting.hpp"

namespace robot::sim {

struct SimContext {
  const render::Scene* scene = nullptr;
  const Actors* actors = nullptr;
  std::vector<LightKey> lighting;
  hal::timestamp_ns start_ns = 0;  // scenario time 0 on the simulated clock
  std::uint64_t seed = 1;

  double scenario_time_s(hal::timestamp_ns t) const { return hal::to_seconds(t - start_ns); }
};

// Pose of a sensor at capture time, kept for ground truth and recording.
struct SensorTruth {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  double position_m[3] = {0, 0, 0};
  double orientation_xyzw[4] = {0, 0, 0, 1};
};

}  // namespace robot::sim
