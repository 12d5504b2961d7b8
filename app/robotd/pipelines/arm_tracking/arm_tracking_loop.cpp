#include "app/robotd/pipelines/arm_tracking/arm_tracking_loop.hpp"

#include "app/robotd/frame_copy.hpp"

namespace robot::app {

ArmTrackingLoop::ArmTrackingLoop(hal::CameraDevice& camera, const articulated::ArmModel& model, const double* q0,
                                 hal::Mailbox<ArmTrackingReport>& out)
    : camera_(camera), out_(out) {
  tracker_.configure(model, articulated::TrackerParams{});
  for (int j = 0; j < model.joint_count(); ++j) q0_[static_cast<std::size_t>(j)] = q0[j];
  r_.joints = model.joint_count();
}

void ArmTrackingLoop::step(hal::timestamp_ns) noexcept {
  const render::CameraIntrinsics& k = tracker_.model().camera;
  hal::ImagePool::Lease lease;
  while (camera_.read(lease) == hal::Status::Ok) {
    const hal::ImageFrame& f = lease.meta();
    if (record_) copy_frame_into(*record_, lease);
    if (f.image.format != hal::PixelFormat::Mono8 || f.image.width != k.width || f.image.height != k.height) {
      ++r_.skipped_frames;
      continue;
    }
    if (!started_) {
      tracker_.reset(q0_.data(), nullptr, f.timestamp_ns);
      started_ = true;
    }
    const articulated::ArmEstimate& e = tracker_.step(f.image.data, f.image.stride_bytes, f.timestamp_ns);
    ++r_.frames;
    r_.timestamp_ns = f.timestamp_ns;
    r_.q_rad = e.q_rad;
    r_.q_sigma_rad = e.q_sigma_rad;
    r_.healthy = e.healthy;
    if (!e.healthy) ++r_.unhealthy_frames;
    r_.occluded_feature_frames += static_cast<std::uint64_t>(e.occluded);
    r_.self_occluded_feature_frames += static_cast<std::uint64_t>(e.self_occluded);
    used_sum_ += e.used;
    r_.mean_features_used = used_sum_ / static_cast<double>(r_.frames);
    out_.publish(r_);
    if (out_q_) out_q_->try_push(r_);  // full: the recorder fell behind; the queue counts it
  }
}

}  // namespace robot::app
