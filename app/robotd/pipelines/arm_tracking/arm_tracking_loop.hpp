#pragma once
// The arm tracking loop: the mono camera's reader, running the articulated tracker on every frame
// and publishing the latest joint estimate (with its sigmas and health) in a mailbox. Frame-driven:
// polled at twice the frame rate. The tracker is configured in the constructor; step() never
// allocates.
#include <array>
#include <cstdint>

#include "app/runtime/loop_body.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "estimation/articulated_tracking/articulated_tracker.hpp"

namespace robot::app {

struct ArmTrackingReport {
  std::int64_t timestamp_ns = 0;
  int joints = 0;
  std::array<double, articulated::kMaxJoints> q_rad{}, q_sigma_rad{};
  std::uint64_t frames = 0, unhealthy_frames = 0, skipped_frames = 0;
  std::uint64_t occluded_feature_frames = 0, self_occluded_feature_frames = 0;
  double mean_features_used = 0;
  bool healthy = false;
};

using ArmEstimateQueue = hal::SpscQueue<ArmTrackingReport, 64>;

class ArmTrackingLoop final : public runtime::LoopBody {
 public:
  // Throws std::invalid_argument for a model the tracker cannot use.
  ArmTrackingLoop(hal::CameraDevice& camera, const articulated::ArmModel& model, const double* q0, hal::Mailbox<ArmTrackingReport>& out);
  void step(hal::timestamp_ns now) noexcept override;
  // Start-up, when recording: a copy of every frame read goes here (the recorder's source).
  void set_recording_pool(hal::ImagePool* pool) { record_ = pool; }
  // Start-up, when recording or serving the live view: each frame's estimate.
  void set_output_feed(ArmEstimateQueue* q) { out_q_ = q; }

 private:
  hal::ImagePool* record_ = nullptr;
  ArmEstimateQueue* out_q_ = nullptr;
  hal::CameraDevice& camera_;
  articulated::ArticulatedTracker tracker_;
  hal::Mailbox<ArmTrackingReport>& out_;
  std::array<double, articulated::kMaxJoints> q0_{};
  bool started_ = false;
  ArmTrackingReport r_;
  double used_sum_ = 0;
};

}  // namespace robot::app
