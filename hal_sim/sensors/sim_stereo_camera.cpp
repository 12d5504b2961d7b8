#include "hal_sim/sensors/sim_stereo_camera.hpp"

#include "hal_sim/sensors/sim_camera.hpp"

namespace robot::sim {

SimStereoCamera::SimStereoCamera(const StereoSpec& spec, const SimContext& ctx) : spec_(spec), ctx_(ctx) {}

render::CameraIntrinsics SimStereoCamera::intrinsics() const {
  return render::CameraIntrinsics::from_hfov(spec_.width, spec_.height, spec_.hfov_rad);
}

hal::Status SimStereoCamera::configure() noexcept {
  if (!ctx_.scene || !ctx_.actors || spec_.width <= 0 || spec_.height <= 0) return hal::Status::InvalidArgument;
  try {
    const std::size_t rects = ctx_.scene->rects.size() + ctx_.actors->max_rects();
    left_.configure(intrinsics(), rects);
    right_.configure(intrinsics(), rects);
    left_.set_outputs(true, false, false);
    right_.set_outputs(false, false, false);
    dynamic_.reserve(ctx_.actors->max_rects());
    if (pool_.configure(4, 2 * static_cast<std::size_t>(spec_.width) * static_cast<std::size_t>(spec_.height)) != hal::Status::Ok)
      return hal::Status::InvalidArgument;
  } catch (const std::bad_alloc&) {
    return hal::Status::Fault;
  }
  return configured();
}

hal::Status SimStereoCamera::read(hal::StereoPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

void SimStereoCamera::capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept {
  if (!active()) return;
  const double t = ctx_.scenario_time_s(now);
  dynamic_.clear();
  ctx_.actors->rects_at(t, dynamic_);
  const Eigen::Isometry3d T_left = world_to_base(truth.pose) * spec_.mount.base_to_optical();
  Eigen::Isometry3d T_right = T_left;
  T_right.translation() += T_left.linear() * Eigen::Vector3d(spec_.baseline_m, 0, 0);
  left_.render(*ctx_.scene, dynamic_, T_left);
  right_.render(*ctx_.scene, dynamic_, T_right);

  hal::StereoPool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) return;
  ++seq_;
  const std::size_t n = static_cast<std::size_t>(spec_.width) * static_cast<std::size_t>(spec_.height);
  hal::StereoFrame& f = lease.meta();
  f.timestamp_ns = now;
  f.sequence = seq_;
  f.device_id = spec_.device_id;
  f.left = {lease.bytes(), spec_.width, spec_.height, spec_.width, hal::PixelFormat::Mono8};
  f.right = {lease.bytes() + n, spec_.width, spec_.height, spec_.width, hal::PixelFormat::Mono8};
  const Light light = light_at(ctx_.lighting, t);
  const std::uint64_t seed = ctx_.seed * 0x9E3779B97F4A7C15ULL + spec_.device_id * 1000003ULL + 2ULL * seq_;
  left_.to_grey(f.left.data, spec_.width, static_cast<float>(light.gain), static_cast<float>(light.offset),
                static_cast<float>(spec_.noise_std), seed);
  right_.to_grey(f.right.data, spec_.width, static_cast<float>(light.gain), static_cast<float>(light.offset),
                 static_cast<float>(spec_.noise_std), seed + 1);
  lease.commit();
  counters_.increment(0);
  truth_out_.try_push(make_sensor_truth(now, seq_, T_left));
}

}  // namespace robot::sim
