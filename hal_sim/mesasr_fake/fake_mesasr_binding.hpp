#pragma once
// The one thing hal_sim's fake libmesasr.so offers beyond Mesa's C API: a way for the simulator
// (a test, or robotd's HIL set-up) to plug a simulated SR3000 into it. The driver never calls
// this; it opens the library by path and talks SR_* to it exactly as to Mesa's. Whoever plugs
// the camera dlopens the same path first (the loader then hands both the same instance) and
// calls mesasr_fake_plug through dlsym.
#include <cstdint>

#include "drivers/hal/clock.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sensors/sim_context.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::sim {

struct FakeMesaCamera {
  TofSpec spec;                        // the sensor model; SR_SetModulationFrequency overrides its frequency
  SimContext ctx;                      // the world it sees (scene and actors stay owned by the caller)
  const hal::Clock* clock = nullptr;   // the robot clock frames are taken on
  // The robot's true state at a time (called on the acquiring thread, inside SR_Acquire).
  void (*truth_at)(void* user, hal::timestamp_ns t, GroundTruth* out) = nullptr;
  // After each capture: its instant and the noise-free z depth (optional; for tests and truth).
  void (*on_capture)(void* user, hal::timestamp_ns t, const float* true_z_m, int width, int height) = nullptr;
  void* user = nullptr;
  bool pace = true;                    // SR_Acquire waits for the next frame of spec.rate_hz, like the camera
  double transfer_ms = 1.0;            // USB transfer after the integration
  unsigned int serial = 0x4000002F;
};

}  // namespace robot::sim

// Plugs the camera in (a copy of *camera is kept), or unplugs it (nullptr): an open handle then
// fails every SR_Acquire until the driver opens the camera again. Returns 0.
extern "C" int mesasr_fake_plug(const robot::sim::FakeMesaCamera* camera);
using mesasr_fake_plug_t = int (*)(const robot::sim::FakeMesaCamera*);
inline constexpr const char* kMesasrFakePlugSymbol = "mesasr_fake_plug";

// Moves scenario time 0 of the plugged camera's world without unplugging it: robotd starts the
// scenario (its actors, lighting and the sensor's distortion episodes) with its loops, after the
// camera was plugged and opened. Returns 0.
extern "C" int mesasr_fake_set_scenario_start(robot::hal::timestamp_ns start_ns);
using mesasr_fake_set_scenario_start_t = int (*)(robot::hal::timestamp_ns);
inline constexpr const char* kMesasrFakeScenarioStartSymbol = "mesasr_fake_set_scenario_start";
