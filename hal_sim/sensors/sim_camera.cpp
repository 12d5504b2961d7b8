#include "hal_sim/sensors/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal_sim/sim_rng.hpp"

namespace robot::sim {

SensorTruth make_sensor_truth(hal::timestamp_ns t, std::uint32_t seq, const Eigen::Isometry3d& T) {
  SensorTruth s;
  s.timestamp_ns = t;
  s.sequence = seq;
  for (int i = 0; i < 3; ++i) s.position_m[i] = T.translation()[i];
  const Eigen::Quaterniond q(T.linear());
  s.orientation_xyzw[0] = q.x();
  s.orientation_xyzw[1] = q.y();
  s.orientation_xyzw[2] = q.z();
  s.orientation_xyzw[3] = q.w();
  return s;
}

SimCamera::SimCamera(const CameraSpec& spec, const SimContext& ctx) : spec_(spec), ctx_(ctx) {
  SimRng rng(ctx.seed * 0x2545F4914F6CDD1DULL + spec.device_id * 7919ULL + 17);
  for (double& p : vib_phase_) p = 2 * std::numbers::pi * rng.uniform();
}

Eigen::Vector2d SimCamera::disturbance(double t, const GroundTruth& truth) noexcept {
  // The suspension answers acceleration with a lag (0.15 s), so a step in speed pitches the body
  // over a few frames rather than at once.
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  accel_filtered_ += (1.0 - std::exp(-dt / 0.15)) * (truth.linear_accel_mps2 - accel_filtered_);
  constexpr double kDeg = std::numbers::pi / 180;
  const double a = spec_.vibration_deg * kDeg * std::min(1.0, std::abs(truth.linear_mps) / spec_.vibration_full_speed_mps);
  const double w = 2 * std::numbers::pi;
  const double roll = a * (0.6 * std::sin(w * 2.3 * t + vib_phase_[0]) + 0.4 * std::sin(w * 5.9 * t + vib_phase_[1]));
  const double pitch = a * (0.6 * std::sin(w * 3.1 * t + vib_phase_[2]) + 0.4 * std::sin(w * 7.3 * t + vib_phase_[3])) -
                       spec_.pitch_per_accel_deg_per_mps2 * kDeg * accel_filtered_;
  return {roll, pitch};
}

hal::Status SimCamera::configure() noexcept {
  if (!ctx_.scene || !ctx_.actors || spec_.width <= 0 || spec_.height <= 0) return hal::Status::InvalidArgument;
  try {
    renderer_.configure(spec_.intrinsics(), ctx_.scene->rects.size() + ctx_.actors->max_rects());
    renderer_.set_outputs(/*depth=*/true, /*incidence=*/false, /*object_ids=*/false);
    dynamic_.reserve(ctx_.actors->max_rects());
    if (spec_.motion_blur_samples > 1) blur_.assign(static_cast<std::size_t>(spec_.width) * static_cast<std::size_t>(spec_.height), 0.0F);
    if (pool_.configure(4, static_cast<std::size_t>(spec_.width) * static_cast<std::size_t>(spec_.height)) != hal::Status::Ok)
      return hal::Status::InvalidArgument;
  } catch (const std::bad_alloc&) {
    return hal::Status::Fault;
  }
  return configured();
}

hal::Status SimCamera::read(hal::ImagePool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

void SimCamera::capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (!active()) return;
  const double t = ctx_.scenario_time_s(now);
  // The body rocks (roll/pitch about base_link) where the odometry says it is level.
  const Eigen::Vector2d rp = disturbance(t, truth);
  Eigen::Isometry3d T_rock = Eigen::Isometry3d::Identity();
  T_rock.linear() = (Eigen::AngleAxisd(rp.y(), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(rp.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Isometry3d T_mount = T_rock * spec_.mount.base_to_optical();
  const Eigen::Isometry3d T_world_cam = world_to_base(truth.pose) * T_mount;
  const int n = std::max(1, spec_.motion_blur_samples);
  if (n > 1) std::fill(blur_.begin(), blur_.end(), 0.0F);
  for (int k = 0; k < n; ++k) {
    // Sub-exposures spread over the exposure that ends at the frame time; the robot's pose is
    // carried back along its current velocity and the actors are posed at each instant.
    const double back = n > 1 ? spec_.exposure_s * (n - 1 - k) / (n - 1) : 0.0;
    BasePose p = truth.pose;
    p.yaw_rad -= truth.angular_radps * back;
    p.x_m -= truth.linear_mps * std::cos(p.yaw_rad) * back;
    p.y_m -= truth.linear_mps * std::sin(p.yaw_rad) * back;
    dynamic_.clear();
    ctx_.actors->rects_at(t - back, dynamic_);
    renderer_.render(*ctx_.scene, dynamic_, world_to_base(p) * T_mount);
    if (n > 1) {
      const std::vector<float>& a = renderer_.albedo();
      const float w = 1.0F / static_cast<float>(n);
      for (std::size_t i = 0; i < blur_.size(); ++i) blur_[i] += w * a[i];
    }
  }

  hal::ImagePool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) return;  // every slot is being read: the frame is lost (counted by the pool)
  ++seq_;
  hal::ImageFrame& f = lease.meta();
  f.timestamp_ns = now;
  f.sequence = seq_;
  f.device_id = spec_.device_id;
  f.image = {lease.bytes(), spec_.width, spec_.height, spec_.width, hal::PixelFormat::Mono8};
  const Light light = light_at(ctx_.lighting, t);
  const std::uint64_t noise_seed = ctx_.seed * 0x9E3779B97F4A7C15ULL + spec_.device_id * 1000003ULL + seq_;
  renderer_.to_grey(n > 1 ? blur_.data() : renderer_.albedo().data(), lease.bytes(), spec_.width,
                    static_cast<float>(light.gain), static_cast<float>(light.offset), static_cast<float>(spec_.noise_std), noise_seed);
  lease.commit();
  counters_.increment(Counter::Frames);
  if (pool_.dropped() != dropped_seen_) {
    counters_.increment(Counter::Dropped, pool_.dropped() - dropped_seen_);
    dropped_seen_ = pool_.dropped();
  }
  truth_out_.try_push(make_sensor_truth(now, seq_, T_world_cam));
}

}  // namespace robot::sim
