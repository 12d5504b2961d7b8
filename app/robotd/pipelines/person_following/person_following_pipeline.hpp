#pragma once
// The person-following pipeline (estimators.person_following, robot file or scenario): the moving-
// object tracker and the following law on every stereo pair (its own loop, frame-driven), steering
// the robot through the steering hook. Report section "follow": frames, the time tracked and lost,
// and in simulation the ground-truth figures (distance to the person and its error from the
// desired distance, the tracked position's error, time on the wrong person, contacts of the robot's
// footprint with people) and follow.png (both paths and the distance over time).
// Recorded (and served live): /person_following/target, the tracked person's centre in base_link
// on every frame with a stereo fix, /person_following/cmd_vel, the following law's wish, and
// /person_following/state, the tracker's and the follower's state per frame (std_msgs/String,
// one JSON object: track, mode, healthy, fix, confidence, the target and the nearest obstacle
// ahead), and /person_following/motion_mask, each frame's motion mask (sensor_msgs/Image mono8,
// 255 = moving), through a pool the loop fills and the recorder drains (full: that frame's mask
// is skipped).
#include <memory>

#include "app/robotd/pipelines/person_following/person_following_loop.hpp"
#include "app/robotd/pipelines/pipeline.hpp"
#include "hal_sim/world/actors.hpp"

namespace robot::app {

bool person_following_wanted(const RobotConfig& cfg, const DeviceSet& devices);
std::unique_ptr<Pipeline> make_person_following_pipeline(const PipelineContext& ctx);

class PersonFollowingPipeline final : public Pipeline, public RecordSource {
 public:
  explicit PersonFollowingPipeline(const PipelineContext& ctx);
  std::vector<runtime::LoopRunner*> runners() override { return {runner_.get()}; }
  std::vector<runtime::LoopRunner*> watched() override { return {runner_.get()}; }
  std::string attach_recording(PipelineRecording& rec) override;
  void report(JsonWriter& j, const ReportView& view) const override;
  void open(RecordingChannels& rec) override;
  void drain(RecordingChannels& rec) noexcept override;

 private:
  FollowFrameQueue out_q_;
  std::uint16_t target_ch_ = 0, cmd_ch_ = 0, state_ch_ = 0, mask_ch_ = 0;
  hal::ImagePool mask_pool_;
  bool record_mask_ = false;
  std::string state_text_;  // the state message's text, its capacity reserved at start-up
  WheelFeedQueue wheel_q_;
  hal::StereoPool record_pool_;
  std::size_t pair_bytes_ = 0;
  PersonFollowingParams params_;
  const sim::Actors* actors_ = nullptr;  // the simulator's people (ground truth for the report), when simulated
  double footprint_radius_m_ = 0.3;
  double camera_half_fov_rad_ = 0.54, camera_x_m_ = 0, camera_y_m_ = 0, camera_yaw_rad_ = 0;
  std::unique_ptr<PersonFollowingLoop> loop_;
  std::unique_ptr<runtime::LoopRunner> runner_;
};

}  // namespace robot::app
