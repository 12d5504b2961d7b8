#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hal_sim/sensors/sim_camera.hpp"
#include "hal_sim/sensors/sim_imu.hpp"
#include "hal_sim/sensors/sim_tof.hpp"
#include "hal_sim/world/world_builder.hpp"

using namespace robot;

namespace {
// A white wall across the robot's path at x = distance, and nothing else.
struct WallWorld {
  sim::WorldSpec spec;
  render::Scene scene;
  std::unique_ptr<sim::Actors> actors;
  sim::SimContext ctx;
  explicit WallWorld(double distance_m, std::uint64_t seed = 1) {
    sim::TextureSpec t;
    t.name = "white";
    t.procedural.size_px = 32;
    t.procedural.mean = 1.0;
    t.procedural.contrast = 0.0;
    t.procedural.speckles = 0;
    spec.textures.push_back(t);
    spec.walls.push_back({{distance_m, 20.0}, {distance_m, -20.0}, 20.0, "white"});
    scene = sim::build_world(spec);
    actors = std::make_unique<sim::Actors>(spec);
    ctx.scene = &scene;
    ctx.actors = actors.get();
    ctx.seed = seed;
  }
};

sim::GroundTruth at_origin(hal::timestamp_ns t) {
  sim::GroundTruth g;
  g.timestamp_ns = t;
  return g;
}

float centre_depth(sim::SimTof& tof) {
  hal::TofPool::Lease lease;
  EXPECT_EQ(tof.read(lease), hal::Status::Ok);
  const auto& f = lease.meta();
  const auto* d = reinterpret_cast<const float*>(f.depth_m.data);
  std::vector<float> v;
  for (int y = f.depth_m.height / 2 - 3; y <= f.depth_m.height / 2 + 3; ++y)
    for (int x = f.depth_m.width / 2 - 3; x <= f.depth_m.width / 2 + 3; ++x) v.push_back(d[y * f.depth_m.width + x]);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

sim::TofSpec level_tof() {
  sim::TofSpec s;
  s.enabled = true;
  s.mount.z_m = 1.0;  // looking straight ahead at the wall
  s.amplitude_at_1m = 60000;
  s.min_amplitude = 20;
  return s;
}
}  // namespace

TEST(SimTof, RangeWrapsAtTheModulationDistance) {
  const double wrap = sim::kSpeedOfLight / (2 * 20e6);
  EXPECT_NEAR(wrap, 7.4948, 1e-3);
  for (double d : {4.0, 9.0}) {
    WallWorld w(d);
    sim::SimTof tof(level_tof(), w.ctx);
    ASSERT_EQ(tof.configure(), hal::Status::Ok);
    ASSERT_EQ(tof.activate(), hal::Status::Ok);
    tof.capture(0, at_origin(0));
    const float z = centre_depth(tof);
    // Wall d metres ahead of the sensor (mounted at x = 0): beyond 7.49 m it reads d - 7.49.
    EXPECT_NEAR(z, d < wrap ? d : d - wrap, 0.05) << "wall at " << d << " m";
  }
}

TEST(SimTof, WeakReturnsAreInvalidNotWrong) {
  WallWorld w(6.0);
  sim::TofSpec s = level_tof();
  s.min_amplitude = 5000;  // the wall at 6 m returns about 60000 * 0.6..1 / 36 < 2000
  sim::SimTof tof(s, w.ctx);
  ASSERT_EQ(tof.configure(), hal::Status::Ok);
  ASSERT_EQ(tof.activate(), hal::Status::Ok);
  tof.capture(0, at_origin(0));
  EXPECT_TRUE(std::isnan(centre_depth(tof)));
  EXPECT_GT(tof.counters()[static_cast<int>(sim::SimTof::Counter::InvalidPixels)].get(), 0u);
}

TEST(SimImu, NoiseMatchesTheConfiguredDensity) {
  sim::ImuSpec s;
  s.enabled = true;
  s.rate_hz = 100;
  sim::SimImu imu(s, 3);
  ASSERT_EQ(imu.configure(), hal::Status::Ok);
  ASSERT_EQ(imu.activate(), hal::Status::Ok);
  std::vector<double> gz, ax, az;
  hal::ImuSample smp;
  for (int i = 0; i < 20000; ++i) {
    imu.capture(static_cast<hal::timestamp_ns>(i) * 10 * hal::kNsPerMs, at_origin(static_cast<hal::timestamp_ns>(i) * 10 * hal::kNsPerMs));
    while (imu.read(smp) == hal::Status::Ok) {
      gz.push_back(smp.rate_of_turn_radps[2]);
      ax.push_back(smp.acceleration_mps2[0]);
      az.push_back(smp.acceleration_mps2[2]);
    }
  }
  ASSERT_EQ(gz.size(), 20000u);
  // First differences cancel the slowly wandering bias: var(diff) = 2 sigma^2.
  auto sigma = [](const std::vector<double>& v) {
    double s2 = 0;
    for (std::size_t i = 1; i < v.size(); ++i) s2 += (v[i] - v[i - 1]) * (v[i] - v[i - 1]);
    return std::sqrt(s2 / (2.0 * (v.size() - 1)));
  };
  const double expect_g = s.gyro_noise_density * std::sqrt(s.rate_hz);
  const double expect_a = s.accel_noise_density * std::sqrt(s.rate_hz);
  EXPECT_NEAR(sigma(gz), expect_g, 0.1 * expect_g);
  EXPECT_NEAR(sigma(ax), expect_a, 0.1 * expect_a);
  double mean_z = 0;
  for (double v : az) mean_z += v;
  EXPECT_NEAR(mean_z / az.size(), 9.80665, 0.1);  // standing still: specific force is +g up
}

TEST(SimImu, TurningRobotReadsItsYawRateAndCentripetalForce) {
  sim::ImuSpec s;
  s.enabled = true;
  s.gyro_noise_density = s.accel_noise_density = 0;
  s.gyro_bias_initial = s.gyro_bias_walk = s.accel_bias_walk = 0;
  sim::SimImu imu(s, 1);
  ASSERT_EQ(imu.configure(), hal::Status::Ok);
  ASSERT_EQ(imu.activate(), hal::Status::Ok);
  sim::GroundTruth g;
  g.linear_mps = 0.5;
  g.angular_radps = 0.4;
  hal::ImuSample smp;
  for (int i = 0; i < 10; ++i) {
    g.timestamp_ns = static_cast<hal::timestamp_ns>(i) * 10 * hal::kNsPerMs;
    g.pose.yaw_rad = 0.4 * 0.01 * i;
    imu.capture(g.timestamp_ns, g);
  }
  while (imu.read(smp) == hal::Status::Ok) {
  }
  EXPECT_NEAR(smp.rate_of_turn_radps[2], 0.4, 1e-6);
  EXPECT_NEAR(smp.acceleration_mps2[1], 0.5 * 0.4, 0.03);  // v * omega towards the centre (left)
}

TEST(SimCamera, SameSeedSameImageOtherSeedOtherNoise) {
  auto grab = [](std::uint64_t seed) {
    WallWorld w(3.0, seed);
    sim::CameraSpec c;
    c.enabled = true;
    c.width = 64;
    c.height = 48;
    c.mount.z_m = 1.0;
    sim::SimCamera cam(c, w.ctx);
    EXPECT_EQ(cam.configure(), hal::Status::Ok);
    EXPECT_EQ(cam.activate(), hal::Status::Ok);
    cam.capture(0, at_origin(0));
    hal::ImagePool::Lease lease;
    EXPECT_EQ(cam.read(lease), hal::Status::Ok);
    const auto& v = lease.meta().image;
    return std::vector<std::uint8_t>(v.data, v.data + v.width * v.height);
  };
  EXPECT_EQ(grab(5), grab(5));
  EXPECT_NE(grab(5), grab(6));
}

TEST(WorldBuilder, MissingTexturesAndImagesAreErrors) {
  sim::WorldSpec spec;
  spec.walls.push_back({{0, 0}, {1, 0}, 2.0, "nope"});
  EXPECT_THROW(sim::build_world(spec), sim::WorldError);
  sim::WorldSpec photo;
  sim::TextureSpec t;
  t.name = "p";
  t.image = "no_such_photo.png";
  photo.textures.push_back(t);
  try {
    sim::build_world(photo);
    FAIL();
  } catch (const sim::WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_photo.png"), std::string::npos);
  }
}

TEST(SimCamera, MotionBlurSmearsAlongTheMotion) {
  // A textured wall 2 m ahead; the robot turns fast, so a long exposure smears columns together.
  sim::WorldSpec spec;
  sim::TextureSpec t;
  t.name = "tex";
  t.procedural.size_px = 128;
  t.procedural.seed = 9;
  spec.textures.push_back(t);
  spec.walls.push_back({{2.0, 20.0}, {2.0, -20.0}, 20.0, "tex"});
  render::Scene scene = sim::build_world(spec);
  sim::Actors actors(spec);
  sim::SimContext ctx;
  ctx.scene = &scene;
  ctx.actors = &actors;
  auto sharpness = [&](int samples) {
    sim::CameraSpec c;
    c.width = 160;
    c.height = 120;
    c.noise_std = 0;
    c.exposure_s = 0.05;
    c.motion_blur_samples = samples;
    c.mount.z_m = 1.0;
    sim::SimCamera cam(c, ctx);
    EXPECT_EQ(cam.configure(), hal::Status::Ok);
    EXPECT_EQ(cam.activate(), hal::Status::Ok);
    sim::GroundTruth g;
    g.angular_radps = 2.0;  // 0.1 rad during the exposure: about 16 px at this focal length
    cam.capture(0, g);
    hal::ImagePool::Lease lease;
    EXPECT_EQ(cam.read(lease), hal::Status::Ok);
    const auto& v = lease.meta().image;
    double grad = 0;  // mean horizontal gradient: falls as the image smears sideways
    for (int y = 0; y < v.height; ++y)
      for (int x = 1; x < v.width; ++x) grad += std::abs(v.data[y * v.width + x] - v.data[y * v.width + x - 1]);
    return grad / (v.width * v.height);
  };
  EXPECT_LT(sharpness(8), 0.6 * sharpness(1));
}
