// The "no allocation in steady state" proof, with the counting allocator linked in.
#include <gtest/gtest.h>

#include <vector>

#include "app/config/robot_config.hpp"
#include "app/robotd/base_io_loop.hpp"
#include "app/robotd/control_loop.hpp"
#include "app/runtime/alloc_counter.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "hal_sim/sim_world.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

namespace {
app::RobotConfig test_config() {
  app::RobotConfig cfg;
  cfg.waypoints = {{2, 0}, {2, 1}, {0, 1}};
  cfg.sim.base.model.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.sim.base.model.wheel_separation_m = cfg.base.wheel_separation_m;
  cfg.odometry.wheel_radius_m = cfg.base.wheel_radius_m;
  cfg.odometry.wheel_separation_m = cfg.base.wheel_separation_m;
  return cfg;
}
}  // namespace

TEST(AllocationCounter, IsActiveAndCanFail) {
  ASSERT_TRUE(runtime::allocation_counting_active());
  const std::uint64_t before = runtime::thread_allocations();
  std::vector<int>* v = new std::vector<int>(100);
  v->push_back(1);
  delete v;
  EXPECT_GE(runtime::thread_allocations() - before, 2u);  // the harness sees allocations
}

TEST(AllocationFree, ControlBaseIoAndSimStepsAfterWarmup) {
  const app::RobotConfig cfg = test_config();
  sim::SimWorld world(cfg.sim.base);
  ASSERT_EQ(world.base().configure(), hal::Status::Ok);
  ASSERT_EQ(world.base().activate(), hal::Status::Ok);
  ASSERT_EQ(world.inputs().configure(), hal::Status::Ok);
  ASSERT_EQ(world.inputs().activate(), hal::Status::Ok);
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  app::ControlLoop control(cfg, wheels, commands, snapshots, &world.inputs());
  app::BaseIoLoop base_io(world.base(), wheels, commands, cfg.safety.command_timeout_s);

  auto cycle = [&](int k) {
    const hal::timestamp_ns t = static_cast<hal::timestamp_ns>(k) * 10 * hal::kNsPerMs;
    for (int p = 0; p < 10; ++p) world.step(t + p * hal::kNsPerMs);
    base_io.step(t);
    control.step(t);
  };
  for (int k = 0; k < 200; ++k) cycle(k);  // warm-up
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const std::uint64_t before = runtime::thread_allocations();
  for (int k = 200; k < 5200; ++k) cycle(k);
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
  app::ControlSnapshot s;
  snapshots.read(s);
  EXPECT_GT(s.odom_distance_m, 0.5);  // the loops did real work while counted
}

TEST(AllocationFree, SpscQueueAndMailbox) {
  struct Sample {
    double v[8];
  };
  auto* q = new hal::SpscQueue<Sample, 256>();
  auto* m = new hal::Mailbox<Sample>();
  Sample s{}, out{};
  for (int i = 0; i < 100; ++i) {
    q->try_push(s);
    q->try_pop(out);
    m->publish(s);
    m->read(out);
  }
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const std::uint64_t before = runtime::thread_allocations();
  for (int i = 0; i < 100000; ++i) {
    s.v[0] = i;
    ASSERT_TRUE(q->try_push(s));
    ASSERT_TRUE(q->try_pop(out));
    m->publish(s);
    m->read(out);
  }
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
  EXPECT_EQ(out.v[0], 99999.0);
  delete q;
  delete m;
}
