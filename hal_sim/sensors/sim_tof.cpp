#include "hal_sim/sensors/sim_tof.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hal_sim/sensors/sim_camera.hpp"

namespace robot::sim {

SimTof::SimTof(const TofSpec& spec, const SimContext& ctx) : spec_(spec), ctx_(ctx), rng_(ctx.seed ^ 0x70F70F70FULL) {}

render::CameraIntrinsics SimTof::intrinsics() const { return spec_.intrinsics(); }

hal::Status SimTof::configure() noexcept {
  if (!ctx_.scene || !ctx_.actors || spec_.modulation_hz <= 0) return hal::Status::InvalidArgument;
  try {
    const render::CameraIntrinsics k = intrinsics();
    renderer_.configure(k, ctx_.scene->rects.size() + ctx_.actors->max_rects());
    dynamic_.reserve(ctx_.actors->max_rects());
    const std::size_t n = static_cast<std::size_t>(spec_.width) * static_cast<std::size_t>(spec_.height);
    ray_norm_.resize(n);
    range_.resize(n);
    for (int y = 0; y < spec_.height; ++y)
      for (int x = 0; x < spec_.width; ++x) {
        const double dx = (x - k.cx) / k.fx, dy = (y - k.cy) / k.fy;
        ray_norm_[static_cast<std::size_t>(y * spec_.width + x)] = static_cast<float>(std::sqrt(dx * dx + dy * dy + 1.0));
      }
    // One slot holds the depth (float) and the amplitude (uint16) planes.
    if (pool_.configure(4, n * (sizeof(float) + sizeof(std::uint16_t))) != hal::Status::Ok) return hal::Status::InvalidArgument;
  } catch (const std::bad_alloc&) {
    return hal::Status::Fault;
  }
  return configured();
}

hal::Status SimTof::read(hal::TofPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

void SimTof::capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (!active()) return;
  const double t = ctx_.scenario_time_s(now);
  for (const TofEpisode& e : spec_.episodes)
    if (e.kind == "blackout" && t >= e.at_s && t < e.at_s + e.duration_s) {
      counters_.increment(Counter::BlackoutFrames);  // the camera delivers nothing (cable, USB reset)
      return;
    }
  dynamic_.clear();
  ctx_.actors->rects_at(t, dynamic_);
  const Eigen::Isometry3d T_world_cam = world_to_base(truth.pose) * spec_.mount.base_to_optical();
  renderer_.render(*ctx_.scene, dynamic_, T_world_cam);

  hal::TofPool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) return;
  ++seq_;
  rng_.reseed(ctx_.seed * 0x9E3779B97F4A7C15ULL + spec_.device_id * 1000003ULL + seq_);
  const int w = spec_.width, h = spec_.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  auto* depth = reinterpret_cast<float*>(lease.bytes());
  auto* amp = reinterpret_cast<std::uint16_t*>(lease.bytes() + n * sizeof(float));

  bool multipath = false, flying = false;
  double strength = 0;
  for (const TofEpisode& e : spec_.episodes)
    if (t >= e.at_s && t < e.at_s + e.duration_s) {
      multipath |= e.kind == "multipath";
      flying |= e.kind == "flying_pixels";
      strength = std::max(strength, e.strength);
    }
  if (multipath || flying) counters_.increment(Counter::DistortedFrames);

  const std::vector<float>& z = renderer_.depth_z_m();
  const std::vector<float>& albedo = renderer_.albedo();
  const std::vector<float>& cosi = renderer_.cos_incidence();
  const double wrap = wrap_distance_m();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::uint64_t invalid = 0;
  for (std::size_t i = 0; i < n; ++i) range_[i] = std::isfinite(z[i]) ? z[i] * ray_norm_[i] : std::numeric_limits<float>::infinity();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      double r = range_[i];
      if (!std::isfinite(r)) {
        depth[i] = kNaN;
        amp[i] = 0;
        ++invalid;
        continue;
      }
      const double a = spec_.amplitude_at_1m * albedo[i] * std::max(0.0F, cosi[i]) / (r * r);
      if (flying && x > 0 && y > 0 && x + 1 < w && y + 1 < h) {
        // Edge pixels see foreground and background at once and report a range in between.
        const double rl = range_[i - 1], rr = range_[i + 1], ru = range_[i - static_cast<std::size_t>(w)], rd = range_[i + static_cast<std::size_t>(w)];
        const double far = std::max({rl, rr, ru, rd, r}), near = std::min({rl, rr, ru, rd, r});
        if (std::isfinite(far) && far - near > 0.25) r = near + (far - near) * rng_.uniform(0.2, 0.8) * strength;
      }
      if (multipath) r += strength * 0.12 * (1.0 - cosi[i]) * std::min(1.0, r / 3.0);  // concave/grazing: too far
      const double sigma = spec_.depth_noise_m * std::sqrt(spec_.amplitude_at_1m / std::max(a, 1.0));
      r += sigma * rng_.normal();
      const double measured = std::fmod(std::max(r, 0.0), wrap);  // phase wraps beyond c / (2 f)
      if (a < spec_.min_amplitude) {
        depth[i] = kNaN;
        ++invalid;
      } else {
        depth[i] = static_cast<float>(measured / ray_norm_[i]);
      }
      amp[i] = static_cast<std::uint16_t>(std::clamp(a * (1.0 + 0.01 * rng_.normal()), 0.0, 65535.0));
    }
  hal::TofFrame& f = lease.meta();
  f.timestamp_ns = now;
  f.sequence = seq_;
  f.device_id = spec_.device_id;
  f.depth_m = {lease.bytes(), w, h, w * static_cast<int>(sizeof(float)), hal::PixelFormat::Float32};
  f.amplitude = {lease.bytes() + n * sizeof(float), w, h, w * static_cast<int>(sizeof(std::uint16_t)), hal::PixelFormat::Mono16};
  f.modulation_frequency_hz = spec_.modulation_hz;
  f.integration_time_ms = 10.0F;
  lease.commit();
  counters_.increment(Counter::Frames);
  counters_.increment(Counter::InvalidPixels, invalid);
  truth_out_.try_push(make_sensor_truth(now, seq_, T_world_cam));
}

}  // namespace robot::sim
