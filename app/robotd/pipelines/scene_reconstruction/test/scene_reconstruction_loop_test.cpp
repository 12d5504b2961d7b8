// The scene reconstruction pipeline's step as robotd runs it (wheel readings in, a camera frame
// read, the reconstruction, the obstacle map, the obstacle stop's mailbox, the recorder's frame
// copy, the map and the point cloud handed to the recorder) on frames of the `corridor` scenario:
// after warm-up it allocates nothing, map and cloud publishing included; the cloud carries the
// newest converged points, oldest first, in the odom frame; its PointCloud2 message is what the
// schema says and `robot info`'s check decodes it.
#include <gtest/gtest.h>

#include <cstring>

#include "app/recording/ros_messages.hpp"
#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_loop.hpp"
#include "app/robotd/pipelines/scene_reconstruction/test/corridor_drive.hpp"
#include "app/runtime/alloc_counter.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::app {
namespace {

const test::CorridorDrive& drive() {
  static const test::CorridorDrive d = test::render_corridor_drive(75);
  return d;
}

struct Rig {
  test::PushedFramesCamera camera;
  WheelFeedQueue wheels;
  hal::Mailbox<ObstacleReport> reports;
  hal::Mailbox<control::ObstacleAhead> ahead;
  hal::ImagePool record_pool, map_pool, cloud_pool;
  SceneLoopParams params;
  std::unique_ptr<SceneReconstructionLoop> loop;
  std::size_t next_wheel = 0;
  std::uint32_t next_frame = 0;

  explicit Rig(std::size_t cloud_capacity) : camera(drive().k.width, drive().k.height) {
    const test::CorridorDrive& d = drive();
    EXPECT_EQ(camera.configure(), hal::Status::Ok);
    EXPECT_EQ(camera.activate(), hal::Status::Ok);
    params.odometry.wheel_radius_m = d.wheel_radius_m;
    params.odometry.wheel_separation_m = d.wheel_separation_m;
    params.grid.min_x_m = -10;  // as the pipeline: 60 m x 12 m at 0.1 m around the start
    params.grid.min_y_m = -6;
    params.grid.cols = 600;
    params.grid.rows = 120;
    params.reconstruction.map_min_updates = 4;  // as the pipeline
    params.reconstruction.map_min_parallax_deg = 7;
    params.cloud_capacity = cloud_capacity;
    loop = std::make_unique<SceneReconstructionLoop>(camera, d.k, d.base_to_optical, params, wheels, reports);
    loop->set_obstacle_feed(&ahead, 0.3);
    EXPECT_EQ(record_pool.configure(8, static_cast<std::size_t>(d.k.width) * static_cast<std::size_t>(d.k.height)), hal::Status::Ok);
    loop->set_recording_pool(&record_pool);
    EXPECT_EQ(map_pool.configure(2, static_cast<std::size_t>(params.grid.cols) * static_cast<std::size_t>(params.grid.rows)), hal::Status::Ok);
    loop->set_map_feed(&map_pool, 1'000'000'000);
    EXPECT_EQ(cloud_pool.configure(2, cloud_capacity * sizeof(CloudPoint)), hal::Status::Ok);
    loop->set_cloud_feed(&cloud_pool, 500'000'000);
  }
  // What the base I/O loop and the camera do before the frame's step: the wheel readings up to the
  // frame's time queued, the frame captured into the device's pool.
  std::int64_t feed_next_frame() {
    const test::CorridorDrive& d = drive();
    const std::int64_t t = d.frame_ns[next_frame];
    while (next_wheel < d.wheels.size() && d.wheels[next_wheel].timestamp_ns <= t) EXPECT_TRUE(wheels.try_push(d.wheels[next_wheel++]));
    EXPECT_TRUE(camera.push(d.frames[next_frame].data(), t, next_frame));
    ++next_frame;
    return t;
  }
};

TEST(SceneReconstructionLoop, StepAllocatesNothingAfterWarmUpPublishingTheMapAndTheCloudIncluded) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  Rig rig(4096);
  std::uint64_t allocations = 0, counted_steps = 0, clouds = 0, maps = 0, copies = 0;
  const std::size_t n = drive().frames.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t t = rig.feed_next_frame();
    const std::uint64_t before = runtime::thread_allocations();
    rig.loop->step(t);
    const std::uint64_t used = runtime::thread_allocations() - before;
    // The recorder's side (another thread in robotd): each slot taken and given back.
    std::uint64_t c = 0, m = 0;
    for (auto l = rig.cloud_pool.acquire_oldest(); l.valid(); l = rig.cloud_pool.acquire_oldest()) ++c;
    for (auto l = rig.map_pool.acquire_oldest(); l.valid(); l = rig.map_pool.acquire_oldest()) ++m;
    for (auto l = rig.record_pool.acquire_oldest(); l.valid(); l = rig.record_pool.acquire_oldest()) ++copies;
    if (i < 25) continue;  // warm-up: the first features converge, the first map and cloud go out
    allocations += used;
    ++counted_steps;
    clouds += c;
    maps += m;
  }
  EXPECT_EQ(rig.loop->frames(), n);
  EXPECT_EQ(rig.loop->frames_without_odometry(), 0u);
  EXPECT_EQ(copies, n);
  EXPECT_EQ(counted_steps, n - 25);
  // The counted steps did publish: a cloud every 0.5 s of frame time, a map every second.
  EXPECT_GE(clouds, 5u);
  EXPECT_GE(maps, 2u);
  ObstacleReport o;
  rig.reports.read(o);
  EXPECT_GT(o.map_points, 30u);
  // The map follows the refined estimates (moves included in the zero allocations).
  EXPECT_GT(rig.loop->map_link().moved(), 0u);
  EXPECT_GT(rig.loop->map_link().live(), 0);
  EXPECT_EQ(allocations, 0u) << "over " << counted_steps << " steps after warm-up";
}

TEST(SceneReconstructionLoop, TheCloudCarriesTheNewestConvergedPointsOldestFirstInTheOdomFrame) {
  // A ring far smaller than the run's points: it wraps, and each cloud is its newest kRing points.
  constexpr std::size_t kRing = 128;
  Rig rig(kRing);
  struct Cloud {
    std::vector<CloudPoint> points;
    std::uint64_t converged_so_far = 0;
  };
  std::vector<Cloud> clouds;
  for (std::size_t i = 0; i < drive().frames.size(); ++i) {
    rig.loop->step(rig.feed_next_frame());
    for (auto l = rig.cloud_pool.acquire_oldest(); l.valid(); l = rig.cloud_pool.acquire_oldest()) {
      const hal::ImageFrame& f = l.meta();
      ASSERT_EQ(f.image.height, 1);
      ASSERT_GT(f.image.width, 0);  // an empty cloud is not sent
      ASSERT_LE(f.image.width, static_cast<int>(kRing));
      EXPECT_EQ(f.image.stride_bytes, f.image.width * 16);
      EXPECT_EQ(f.timestamp_ns, drive().frame_ns[i]);
      Cloud c;
      c.points.resize(static_cast<std::size_t>(f.image.width));
      std::memcpy(c.points.data(), l.bytes(), c.points.size() * sizeof(CloudPoint));
      ObstacleReport o;
      rig.reports.read(o);
      c.converged_so_far = o.map_points;
      clouds.push_back(std::move(c));
    }
  }
  ObstacleReport o;
  rig.reports.read(o);
  ASSERT_GT(o.map_points, 2u * kRing);  // the ring wrapped
  ASSERT_GE(clouds.size(), 2u);
  const std::vector<CloudPoint>& last = clouds.back().points;
  ASSERT_EQ(last.size(), kRing);
  // The corridor: 3 m wide, 2.6 m high, the robot driving along +x from 0 (odom = world here: the
  // odometry is exact). Every point inside, ahead of the start, grey levels of a texture.
  for (const CloudPoint& p : last) {
    EXPECT_GT(p.x, 0.0F);
    EXPECT_LT(p.x, 12.0F);
    EXPECT_LT(std::abs(p.y), 1.8F);
    EXPECT_GT(p.z, -0.3F);
    EXPECT_LT(p.z, 2.9F);
    EXPECT_GT(p.intensity, 0.0F);
    EXPECT_LT(p.intensity, 255.0F);
  }
  // Oldest first: a cloud is the one before shifted by the n points converged since, so (when n is
  // under the ring's size) the previous cloud's last points from its n-th on start the new one.
  int checked = 0;
  for (std::size_t k = 1; k < clouds.size(); ++k) {
    const Cloud &a = clouds[k - 1], &b = clouds[k];
    const std::uint64_t n = b.converged_so_far - a.converged_so_far;
    if (a.points.size() != kRing || b.points.size() != kRing || n >= kRing) continue;
    EXPECT_EQ(std::memcmp(a.points.data() + n, b.points.data(), (kRing - n) * sizeof(CloudPoint)), 0)
        << "cloud " << k << " does not continue the one before (" << n << " converged between them)";
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no two full clouds less than a ring apart";
}

TEST(SceneReconstructionLoop, PointCloud2MessageIsTheSchemasLayoutAndDecodes) {
  const CloudPoint pts[2] = {{1.0F, 2.0F, 0.25F, 100.0F}, {-1.5F, 0.5F, 1.0F, 30.0F}};
  const recording::PointField fields[] = {{"x", 0, recording::kPointFieldFloat32},
                                          {"y", 4, recording::kPointFieldFloat32},
                                          {"z", 8, recording::kPointFieldFloat32},
                                          {"intensity", 12, recording::kPointFieldFloat32}};
  std::vector<std::uint8_t> buf;
  recording::encode_point_cloud2(buf, 1'500'000'000, "odom", fields, 4, 16, 2, reinterpret_cast<const std::uint8_t*>(pts));
  std::int64_t stamp = 0;
  EXPECT_EQ(recording::check_message(recording::kPointCloud2Schema.name, "cdr", buf.data(), buf.size(), &stamp),
            recording::MessageCheck::Decoded);
  EXPECT_EQ(stamp, 1'500'000'000);
  // The points are the message's last 32 bytes before is_dense (CDR: uint8[] then a bool).
  ASSERT_GT(buf.size(), 33u);
  EXPECT_EQ(std::memcmp(buf.data() + buf.size() - 33, pts, 32), 0);
  EXPECT_EQ(buf.back(), 1);  // is_dense
  EXPECT_EQ(recording::check_message(recording::kPointCloud2Schema.name, "cdr", buf.data(), buf.size() - 9),
            recording::MessageCheck::Undecodable);
  // A second, smaller cloud into the same buffer does not allocate (the recorder's buffer is reused).
  const std::size_t cap = buf.capacity();
  const std::uint64_t before = runtime::thread_allocations();
  recording::encode_point_cloud2(buf, 2'000'000'000, "odom", fields, 4, 16, 1, reinterpret_cast<const std::uint8_t*>(pts));
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
  EXPECT_EQ(buf.capacity(), cap);
}

}  // namespace
}  // namespace robot::app
