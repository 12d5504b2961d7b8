// Costs of the real-time building blocks, each beside the obvious peer so the ratio is what counts:
// the lock-free SPSC queue and mailbox against a mutex-guarded queue / value, and one control cycle.
#include <benchmark/benchmark.h>

#include <deque>
#include <mutex>
#include <thread>

#include "app/config/robot_config.hpp"
#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/control_loop.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "hal_sim/sim_world.hpp"

using namespace robot;

namespace {
struct Sample {
  std::int64_t t;
  double v[6];
};

app::RobotConfig bench_config() {
  app::RobotConfig cfg;
  cfg.waypoints = {{50, 0}, {50, 50}, {0, 50}, {0, 0}};
  cfg.sim.base.model.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.sim.base.model.wheel_separation_m = cfg.base.wheel_separation_m;
  cfg.odometry.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.odometry.wheel_separation_m = cfg.base.wheel_separation_m;
  return cfg;
}

template <typename Queue>
void two_thread_transfer(benchmark::State& state, Queue& q) {
  constexpr int kItems = 100000;
  for (auto _ : state) {
    std::thread producer([&] {
      Sample s{};
      for (int i = 0; i < kItems; ++i) {
        s.t = i;
        while (!q.push(s)) std::this_thread::yield();
      }
    });
    Sample out{};
    for (int got = 0; got < kItems;)
      if (q.pop(out)) ++got;
    producer.join();
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations() * kItems);
}

struct LockFreeQueue {
  hal::SpscQueue<Sample, 1024> q;
  bool push(const Sample& s) { return q.try_push(s); }
  bool pop(Sample& s) { return q.try_pop(s); }
};

struct MutexQueue {
  std::mutex m;
  std::deque<Sample> q;
  bool push(const Sample& s) {
    std::lock_guard<std::mutex> l(m);
    if (q.size() >= 1024) return false;
    q.push_back(s);
    return true;
  }
  bool pop(Sample& s) {
    std::lock_guard<std::mutex> l(m);
    if (q.empty()) return false;
    s = q.front();
    q.pop_front();
    return true;
  }
};
}  // namespace

static void BM_SpscQueue_TwoThreads(benchmark::State& state) {
  auto q = std::make_unique<LockFreeQueue>();
  two_thread_transfer(state, *q);
}
BENCHMARK(BM_SpscQueue_TwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_MutexDequeQueue_TwoThreads(benchmark::State& state) {
  MutexQueue q;
  two_thread_transfer(state, q);
}
BENCHMARK(BM_MutexDequeQueue_TwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_Mailbox_PublishRead(benchmark::State& state) {
  hal::Mailbox<Sample> m;
  Sample s{}, out{};
  for (auto _ : state) {
    s.t++;
    m.publish(s);
    m.read(out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_Mailbox_PublishRead);

static void BM_MutexValue_PublishRead(benchmark::State& state) {
  std::mutex mu;
  Sample shared{}, s{}, out{};
  for (auto _ : state) {
    s.t++;
    {
      std::lock_guard<std::mutex> l(mu);
      shared = s;
    }
    {
      std::lock_guard<std::mutex> l(mu);
      out = shared;
    }
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_MutexValue_PublishRead);

// One 10 ms control period: ten 1 kHz physics steps, a base I/O cycle and a control cycle.
static void BM_ControlPeriod_WithSimBase(benchmark::State& state) {
  const app::RobotConfig cfg = bench_config();
  sim::SimWorld world(cfg.sim.base);
  world.base().configure();
  world.base().activate();
  world.inputs().configure();
  world.inputs().activate();
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  app::ControlLoop control(cfg, wheels, commands, snapshots, &world.inputs());
  app::BaseIoLoop base_io(world.base(), wheels, commands, cfg.safety.command_timeout_s);
  hal::timestamp_ns t = 0;
  for (auto _ : state) {
    for (int p = 0; p < 10; ++p) world.step(t + p * hal::kNsPerMs);
    base_io.step(t);
    control.step(t);
    t += 10 * hal::kNsPerMs;
  }
}
BENCHMARK(BM_ControlPeriod_WithSimBase);

// The control step alone, fed a fresh wheel reading each cycle.
static void BM_ControlStep(benchmark::State& state) {
  const app::RobotConfig cfg = bench_config();
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  app::ControlLoop control(cfg, wheels, commands, snapshots, nullptr);
  hal::WheelState ws;
  hal::timestamp_ns t = 0;
  for (auto _ : state) {
    ws.timestamp_ns = t;
    ws.sequence++;
    ws.position_rad[0] += 0.05;
    ws.position_rad[1] += 0.051;
    wheels.publish(ws);
    control.step(t);
    t += 10 * hal::kNsPerMs;
  }
}
BENCHMARK(BM_ControlStep);
