// hal_sim's fake libmesasr.so: Mesa's SR3000 C API on top of the simulated ToF sensor (SimTof).
// It keeps the vendor library's conventions where a driver could get them wrong: distances are
// 16-bit words with 0xFFFF at the wrap distance of the current modulation frequency and two low
// bits of noise, pixels under the sensor's amplitude floor read 0, SR_Acquire blocks for the
// integration and the transfer (a frame period of the sensor model in all), and an unplugged camera fails every call until
// it is opened again. The layouts and enum values are written from the public API documentation,
// independently of the driver's declarations, so that a mismatch between the two shows in tests.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "hal_sim/mesasr_fake/fake_mesasr_binding.hpp"
#include "hal_sim/sensors/sim_tof.hpp"

#define SR_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

#pragma pack(push, 4)
struct ImgEntry {  // definesSR.h's _ImgEntry: imgType, dataType, data, width, height
  int img_type;    // IT_DISTANCE = 0, IT_AMPLITUDE = 1
  int data_type;   // DT_USHORT = 3
  void* data;
  std::uint16_t width;
  std::uint16_t height;
};
#pragma pack(pop)

constexpr double kModulationHz[] = {40e6, 30e6, 21e6, 20e6, 19e6};  // MF_40MHz .. MF_19MHz

struct FakeSr3000 {
  std::mutex mutex;
  bool plugged = false;
  std::uint64_t generation = 0;       // bumped by every plug and unplug
  std::uint64_t open_generation = ~0ULL;
  robot::sim::FakeMesaCamera cam;
  std::unique_ptr<robot::sim::SimTof> tof;
  bool tof_stale = true;
  int mode = 0;
  int modulation_code = 3;            // MF_20MHz, the SR3000's default
  unsigned char integration_code = 49;  // 10 ms
  bool auto_exposure = false;
  int timeout_ms = 3000;
  std::vector<float> ray_norm;
  std::vector<std::uint16_t> distance, amplitude;
  ImgEntry images[2]{};
  std::uint32_t noise = 0x9E3779B9u;

  bool usable(void* handle) const { return handle == this && plugged && open_generation == generation; }
  std::uint32_t next_noise() {  // xorshift32: the meaningless low bits of each distance word
    noise ^= noise << 13;
    noise ^= noise >> 17;
    noise ^= noise << 5;
    return noise;
  }
};

FakeSr3000& fake() {
  static FakeSr3000 f;
  return f;
}

void wait_until(const robot::hal::Clock& clock, robot::hal::timestamp_ns t) {
  for (robot::hal::timestamp_ns now = clock.now(); now < t; now = clock.now())
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<robot::hal::timestamp_ns>(t - now, 2'000'000)));
}

// (Re)builds the sensor for the current modulation frequency. Not in the steady state.
bool rebuild_sensor(FakeSr3000& f) {
  robot::sim::TofSpec spec = f.cam.spec;
  spec.modulation_hz = kModulationHz[f.modulation_code];
  f.tof = std::make_unique<robot::sim::SimTof>(spec, f.cam.ctx);
  if (f.tof->configure() != robot::hal::Status::Ok || f.tof->activate() != robot::hal::Status::Ok) return false;
  const auto k = f.tof->intrinsics();
  const int w = spec.width, h = spec.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  f.ray_norm.resize(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = (x - k.cx) / k.fx, dy = (y - k.cy) / k.fy;
      f.ray_norm[static_cast<std::size_t>(y * w + x)] = static_cast<float>(std::sqrt(dx * dx + dy * dy + 1.0));
    }
  f.distance.assign(n, 0);
  f.amplitude.assign(n, 0);
  f.images[0] = {0, 3, f.distance.data(), static_cast<std::uint16_t>(w), static_cast<std::uint16_t>(h)};
  f.images[1] = {1, 3, f.amplitude.data(), static_cast<std::uint16_t>(w), static_cast<std::uint16_t>(h)};
  f.tof_stale = false;
  return true;
}

int acquire(FakeSr3000& f, std::unique_lock<std::mutex>& lock) {
  if (f.tof_stale && !rebuild_sensor(f)) return -1;
  const robot::hal::Clock& clock = *f.cam.clock;
  const double integration_ms = (f.integration_code + 1) * 0.2;
  const auto half_integration = static_cast<robot::hal::timestamp_ns>(integration_ms * 0.5e6);
  const auto transfer = static_cast<robot::hal::timestamp_ns>(f.cam.transfer_ms * 1e6);
  // A software-triggered SR3000: the integration starts with the call, the transfer follows, and
  // the two together last at least one frame period of the sensor model.
  const auto period = static_cast<robot::hal::timestamp_ns>(1e9 / f.cam.spec.rate_hz);
  const robot::hal::timestamp_ns start = clock.now();
  const std::uint64_t generation = f.generation;
  if (f.cam.pace) {
    lock.unlock();
    wait_until(clock, start + half_integration);
    lock.lock();
    if (f.generation != generation) return -1;  // unplugged meanwhile
  }
  const robot::hal::timestamp_ns t_mid = f.cam.pace ? clock.now() : start;  // the middle of the integration
  robot::sim::GroundTruth truth;
  truth.timestamp_ns = t_mid;
  if (f.cam.truth_at) f.cam.truth_at(f.cam.user, t_mid, &truth);
  f.tof->capture(t_mid, truth);
  robot::hal::TofPool::Lease lease;
  if (f.tof->read(lease) != robot::hal::Status::Ok) return -1;  // a blackout: no frame, the call times out
  if (f.cam.on_capture)
    f.cam.on_capture(f.cam.user, t_mid, f.tof->true_depth_z_m().data(), f.cam.spec.width, f.cam.spec.height);
  const robot::hal::TofFrame& frame = lease.meta();
  const double wrap = f.tof->wrap_distance_m();
  const std::size_t n = f.distance.size();
  const auto* z = reinterpret_cast<const float*>(frame.depth_m.data);
  const auto* a = reinterpret_cast<const std::uint16_t*>(frame.amplitude.data);
  for (std::size_t i = 0; i < n; ++i) {
    f.amplitude[i] = a[i];
    if (!std::isfinite(z[i])) {
      f.distance[i] = 0;  // under the amplitude floor the library reports no distance
      continue;
    }
    const double units = std::floor(static_cast<double>(z[i]) * f.ray_norm[i] / wrap * 65536.0);
    const auto step = static_cast<std::uint32_t>(std::clamp(units, 4.0, 65535.0)) & 0xFFFCu;
    f.distance[i] = static_cast<std::uint16_t>(step | (f.next_noise() & 0x3u));
  }
  lease.release();
  if (f.cam.pace) {
    lock.unlock();
    wait_until(clock, start + std::max(period, 2 * half_integration + transfer));
    lock.lock();
  }
  return static_cast<int>(n * 2 * sizeof(std::uint16_t));
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int mesasr_fake_plug(const robot::sim::FakeMesaCamera* camera) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  ++f.generation;
  f.plugged = camera != nullptr;
  if (camera) {
    f.cam = *camera;
    f.tof_stale = true;
  }
  return 0;
}

extern "C" __attribute__((visibility("default"))) int mesasr_fake_set_scenario_start(robot::hal::timestamp_ns start_ns) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  f.cam.ctx.start_ns = start_ns;
  if (f.tof) f.tof->set_scenario_start(start_ns);
  return 0;
}

SR_EXPORT int SR_OpenUSB(void** cam, unsigned int serial) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!cam || !f.plugged || !f.cam.clock || (serial != 0 && serial != f.cam.serial)) return 0;  // no camera found
  f.open_generation = f.generation;
  // A camera opened afresh starts from its defaults. The sensor is built here, not in the first
  // SR_Acquire, so that no acquisition takes longer than the camera's.
  f.modulation_code = 3;
  f.integration_code = 49;
  if (!rebuild_sensor(f)) return 0;
  *cam = &f;
  return 1;
}

SR_EXPORT int SR_Close(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (cam != &f) return -1;
  f.open_generation = ~0ULL;
  return 0;
}

SR_EXPORT int SR_SetMode(void* cam, int mode) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam)) return -1;
  f.mode = mode;
  return 0;
}

SR_EXPORT int SR_GetMode(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  return f.usable(cam) ? f.mode : -1;
}

SR_EXPORT int SR_SetModulationFrequency(void* cam, int code) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam) || code < 0 || code > 4) return -1;  // the SR3000 runs 40, 30, 21, 20, 19 MHz
  if (code == f.modulation_code && !f.tof_stale) return 0;
  f.modulation_code = code;
  return rebuild_sensor(f) ? 0 : -1;
}

SR_EXPORT int SR_GetModulationFrequency(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  return f.usable(cam) ? f.modulation_code : -1;
}

SR_EXPORT int SR_SetIntegrationTime(void* cam, unsigned char code) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam)) return -1;
  f.integration_code = code;
  return 0;
}

SR_EXPORT unsigned char SR_GetIntegrationTime(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  return f.usable(cam) ? f.integration_code : 0;
}

SR_EXPORT int SR_SetAutoExposure(void* cam, unsigned char min_int, unsigned char max_int, unsigned char, unsigned char) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam)) return -1;
  f.auto_exposure = min_int != 0xff;
  // The simulated scene needs no adjustment: with auto exposure the middle of the range is used.
  if (f.auto_exposure) f.integration_code = static_cast<unsigned char>((min_int + max_int) / 2 > 49 ? 49 : (min_int + max_int) / 2);
  return 0;
}

SR_EXPORT void SR_SetTimeout(void* cam, int ms) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (f.usable(cam)) f.timeout_ms = ms;
}

SR_EXPORT unsigned int SR_GetRows(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  return f.usable(cam) ? static_cast<unsigned int>(f.cam.spec.height) : 0;
}

SR_EXPORT unsigned int SR_GetCols(void* cam) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  return f.usable(cam) ? static_cast<unsigned int>(f.cam.spec.width) : 0;
}

SR_EXPORT int SR_Acquire(void* cam) {
  FakeSr3000& f = fake();
  std::unique_lock<std::mutex> lock(f.mutex);
  if (!f.usable(cam)) return -1;
  return acquire(f, lock);
}

SR_EXPORT int SR_GetImageList(void* cam, ImgEntry** list) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam) || !list || f.tof_stale) return -1;
  *list = f.images;
  return 2;
}

SR_EXPORT void* SR_GetImage(void* cam, unsigned char index) {
  FakeSr3000& f = fake();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.usable(cam) || index > 1 || f.tof_stale) return nullptr;
  return f.images[index].data;
}
