#pragma once
// The scene reconstruction pipeline (estimators.scene_reconstruction): the hybrid monocular
// reconstruction on every mono camera frame (its own loop, frame-driven) and the obstacle map from
// its points. Runs when the robot file asks for it and the robot has a mono camera. Reports
// "scene_reconstruction" (frames, points, the nearest obstacle in the corridor at the end).
// It feeds the safety supervisor's obstacle stop. When recording, the recorder takes copies of the
// frames it reads (it is the camera's only reader), and /scene_reconstruction/obstacle_map carries the
// obstacle map once a second (nav_msgs/OccupancyGrid in odom) and /scene_reconstruction/points the
// newest converged points twice a second (sensor_msgs/PointCloud2 in odom: x, y, z, intensity).
#include <memory>

#include "app/robotd/pipelines/pipeline.hpp"
#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_loop.hpp"

namespace robot::app {

bool scene_reconstruction_wanted(const RobotConfig& cfg, const DeviceSet& devices);
std::unique_ptr<Pipeline> make_scene_reconstruction_pipeline(const PipelineContext& ctx);

class SceneReconstructionPipeline final : public Pipeline, public RecordSource {
 public:
  explicit SceneReconstructionPipeline(const PipelineContext& ctx);
  std::vector<runtime::LoopRunner*> runners() override { return {runner_.get()}; }
  std::vector<runtime::LoopRunner*> watched() override { return {runner_.get()}; }
  std::string attach_recording(PipelineRecording& rec) override;
  void report(JsonWriter& j, const ReportView& view) const override;
  void open(RecordingChannels& rec) override;
  void drain(RecordingChannels& rec) noexcept override;

 private:
  hal::ImagePool map_pool_;
  std::uint16_t map_ch_ = 0;
  hal::ImagePool cloud_pool_;
  std::uint16_t cloud_ch_ = 0;
  std::size_t cloud_capacity_ = 0;
  scene::ObstacleGridParams grid_;
  WheelFeedQueue wheel_q_;
  hal::ImagePool record_pool_;
  std::size_t frame_bytes_ = 0;
  mutable hal::Mailbox<ObstacleReport> obstacles_;
  std::unique_ptr<SceneReconstructionLoop> loop_;
  std::unique_ptr<runtime::LoopRunner> runner_;
};

}  // namespace robot::app
