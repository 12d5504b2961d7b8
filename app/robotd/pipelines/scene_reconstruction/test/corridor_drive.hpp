#pragma once
// A drive down the `corridor` scenario as the scene reconstruction loop sees it, for its unit test
// and its benchmark: the scenario's world (hal_sim's builder) rendered by its mono camera (640 x 480,
// its intrinsics, distortion, mount and noise) from a base driving straight ahead at 0.4 m/s while
// the body rocks by up to a degree (the vibration the odometry does not see), the wheel readings of
// that drive at 100 Hz, and a camera device that hands the frames out as a driver does (a fixed
// pool, leases).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "app/robotd/sim_config.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/world/world_builder.hpp"

namespace robot::app::test {

struct CorridorDrive {
  render::CameraIntrinsics k;
  Eigen::Isometry3d base_to_optical = Eigen::Isometry3d::Identity();
  double wheel_radius_m = 0, wheel_separation_m = 0;
  std::vector<std::int64_t> frame_ns;
  std::vector<std::vector<std::uint8_t>> frames;  // mono8, width x height
  std::vector<Eigen::Isometry3d> T_world_base;    // the base of each frame (level: what exact odometry says)
  std::vector<Eigen::Isometry3d> T_world_cam;     // the true camera of each frame (rocking included)
  std::vector<hal::WheelState> wheels;            // 100 Hz, from t = 0 to the last frame
};

// n_frames at the camera's rate (15 Hz): about 0.027 m between frames at 0.4 m/s.
inline CorridorDrive render_corridor_drive(int n_frames, std::uint64_t seed = 2) {
  const RobotConfig cfg = load_sim_config("corridor");
  const sim::CameraSpec& cam = cfg.sensors.mono;
  CorridorDrive d;
  d.k = cam.intrinsics();
  d.base_to_optical = cam.mount.base_to_optical();
  d.wheel_radius_m = cfg.base.wheel_radius_m;
  d.wheel_separation_m = cfg.base.wheel_separation_m;
  const render::Scene scene = sim::build_world(cfg.world);
  render::Renderer r;
  r.configure(d.k, scene.rects.size() + 16);
  const double speed = 0.4, dt_frame = 1.0 / cam.rate_hz;
  // Speed ramps up over the first second (the body at rest first, level).
  auto x_at = [&](double t) { return t < 1.0 ? 0.5 * speed * t * t : speed * (t - 0.5); };
  const double t_end = (n_frames - 1) * dt_frame;
  for (int i = 0; 0.01 * i <= t_end + 1e-9; ++i) {
    const double t = 0.01 * i;
    hal::WheelState w;
    w.timestamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    w.sequence = static_cast<std::uint32_t>(i);
    w.position_rad[hal::kLeft] = w.position_rad[hal::kRight] = x_at(t) / d.wheel_radius_m;
    d.wheels.push_back(w);
  }
  const double amp = cam.vibration_deg * M_PI / 180;
  for (int i = 0; i < n_frames; ++i) {
    const double t = i * dt_frame;
    const double ramp = std::min(1.0, t);
    const double roll = ramp * amp * 0.7 * std::sin(2 * M_PI * 1.3 * t + 0.3 * static_cast<double>(seed));
    const double pitch = ramp * amp * std::sin(2 * M_PI * 2.1 * t + 0.5);
    Eigen::Isometry3d T_base = Eigen::Isometry3d::Identity();
    T_base.translation() = Eigen::Vector3d(cfg.sim.base.start.x_m + x_at(t), cfg.sim.base.start.y_m, 0);
    Eigen::Isometry3d T_rock = Eigen::Isometry3d::Identity();
    T_rock.linear() = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
    d.T_world_base.push_back(T_base);
    d.T_world_cam.push_back(T_base * T_rock * d.base_to_optical);
    r.render(scene, {}, d.T_world_cam.back());
    d.frames.emplace_back(static_cast<std::size_t>(d.k.width) * static_cast<std::size_t>(d.k.height));
    r.to_grey(d.frames.back().data(), d.k.width, 1.0F, 0.0F, static_cast<float>(cam.noise_std), seed * 1000 + static_cast<std::uint64_t>(i));
    d.frame_ns.push_back(static_cast<std::int64_t>(std::llround(t * 1e9)));
  }
  return d;
}

// A mono camera device serving frames pushed into its pool (allocated by configure()).
class PushedFramesCamera final : public hal::CameraDevice {
 public:
  PushedFramesCamera(int width, int height) : width_(width), height_(height) {}
  const char* name() const noexcept override { return "pushed_frames"; }
  hal::Status configure() noexcept override {
    const hal::Status s = pool_.configure(4, static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    if (s == hal::Status::Ok) state_ = hal::DeviceState::Configured;
    return s;
  }
  hal::Status activate() noexcept override {
    state_ = hal::DeviceState::Active;
    return hal::Status::Ok;
  }
  hal::Status deactivate() noexcept override {
    state_ = hal::DeviceState::Configured;
    return hal::Status::Ok;
  }
  hal::DeviceState state() const noexcept override { return state_; }
  std::span<const hal::NamedCounter> counters() const noexcept override { return {}; }
  hal::Status read(hal::ImagePool::Lease& out) noexcept override {
    out = pool_.acquire_oldest();
    return out.valid() ? hal::Status::Ok : hal::Status::NoData;
  }
  // As a driver's capture does: the frame copied into a slot and committed (no allocation).
  bool push(const std::uint8_t* pixels, std::int64_t t_ns, std::uint32_t sequence) noexcept {
    hal::ImagePool::Lease slot = pool_.acquire_for_write();
    if (!slot.valid()) return false;
    std::memcpy(slot.bytes(), pixels, slot.size_bytes());
    hal::ImageFrame& f = slot.meta();
    f.timestamp_ns = t_ns;
    f.sequence = sequence;
    f.image = {slot.bytes(), width_, height_, width_, hal::PixelFormat::Mono8};
    slot.commit();
    return true;
  }

 private:
  int width_, height_;
  hal::ImagePool pool_;
  hal::DeviceState state_ = hal::DeviceState::Unconfigured;
};

}  // namespace robot::app::test
