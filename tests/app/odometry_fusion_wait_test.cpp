// The ToF fusion loop applies a registration at its frame's instant although it arrives after the
// IMU and the wheels have moved on (a frame transfer and a registration later): it holds their
// samples until the camera has delivered, but never more than the camera wait behind its clock,
// so a camera that stops does not freeze the estimate; a registration later than that is counted.
#include <gtest/gtest.h>

#include "app/robotd/pipelines/tof_odometry/odometry_fusion_loop.hpp"

namespace app = robot::app;
namespace tof = robot::tof;

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct FusionRig {
  app::ImuQueue imu;
  app::WheelFeedQueue wheels;
  app::MotionQueue motions;
  robot::hal::Mailbox<app::FusedOdometry> out;
  app::OdometryFusionLoop loop;
  std::int64_t imu_until = 0;

  // The loop starts (its filter at t = 0) before the first sample, as in robotd.
  explicit FusionRig(std::int64_t camera_wait_ns) : loop(params(), {}, imu, wheels, motions, out, camera_wait_ns) { loop.step(0); }

  static tof::TofOdometryParams params() {
    tof::TofOdometryParams p;
    p.intrinsics = {176, 144, 200, 200, 88, 72};
    return p;
  }
  // IMU and wheels at 100 Hz up to t (ms), standing still.
  void sensors_until(std::int64_t t_ms) {
    for (std::int64_t t = imu_until + 10; t <= t_ms; t += 10) {
      robot::hal::ImuSample s;
      s.timestamp_ns = t * kMs;
      s.acceleration_mps2[2] = 9.81;
      ASSERT_TRUE(imu.try_push(s));
      robot::hal::WheelState w;
      w.timestamp_ns = t * kMs;
      ASSERT_TRUE(wheels.try_push(w));
    }
    imu_until = t_ms;
  }
  void motion(std::int64_t t_ms, bool first = false) {
    tof::PlanarMotion m;
    m.timestamp_ns = t_ms * kMs;
    m.previous_ns = (t_ms - 40) * kMs;
    m.has_previous = !first;
    m.valid = !first;
    m.inliers = 50;
    m.rms_m = 0.002;
    m.spread_m = 1.0;
    ASSERT_TRUE(motions.try_push(m));
  }
  app::FusedOdometry step(std::int64_t now_ms) {
    loop.step(now_ms * kMs);
    app::FusedOdometry f;
    out.read(f);
    return f;
  }
};

}  // namespace

TEST(OdometryFusionWait, WithoutACameraStreamTheFilterFollowsTheImuAndWheels) {
  FusionRig rig(120 * kMs);
  rig.sensors_until(500);
  EXPECT_EQ(rig.step(500).timestamp_ns, 500 * kMs);
}

TEST(OdometryFusionWait, TheImuAndWheelsWaitForTheCameraSoARegistrationIsAppliedAtItsFrame) {
  FusionRig rig(120 * kMs);
  rig.motion(360, true);
  rig.motion(400);
  rig.sensors_until(500);
  EXPECT_EQ(rig.step(500).timestamp_ns, 400 * kMs);  // held at the camera's last frame
  rig.motion(440);
  const app::FusedOdometry f = rig.step(500);
  EXPECT_EQ(f.timestamp_ns, 440 * kMs);
  EXPECT_EQ(f.counters.registrations, 2u);
  EXPECT_EQ(f.counters.late_registrations, 0u);
}

TEST(OdometryFusionWait, ACameraThatStopsHoldsTheEstimateBackByTheWaitAtMostAndALateFrameIsCounted) {
  FusionRig rig(120 * kMs);
  rig.motion(360, true);
  rig.motion(400);
  rig.sensors_until(1000);
  EXPECT_EQ(rig.step(1000).timestamp_ns, 880 * kMs);  // 1000 - 120: not frozen at 400
  rig.motion(440);  // a frame that took 560 ms
  const app::FusedOdometry f = rig.step(1000);
  EXPECT_EQ(f.counters.registrations, 2u);
  EXPECT_EQ(f.counters.late_registrations, 1u);
}
