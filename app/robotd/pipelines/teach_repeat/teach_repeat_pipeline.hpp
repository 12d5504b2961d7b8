#pragma once
// robotd's visual teach and repeat (robotd --teach DIR / --repeat DIR): the forward camera's
// frame-driven loop (teach_repeat_loop.hpp). In simulation a teacher drives the teach run
// (app/robotd/truth_driver.hpp). Teach writes the map directory when the run ends
// (with, in simulation, the teach run's true path for evaluating later repeats); repeat claims the
// steering and drives the route from the map alone. Report sections `teach` and `repeat`:
// key images, tracked points, current node, and in simulation the lateral error of the true path
// against the taught one. Not yet: recording with it on (refused, as scene_reconstruction), the
// obstacle stop's use while repeating, MCAP input.
#include <memory>
#include <string>

#include "app/robotd/pipelines/pipeline.hpp"
#include "app/robotd/pipelines/teach_repeat/teach_repeat_loop.hpp"
#include "app/robotd/truth_driver.hpp"

namespace robot::app {

bool teach_repeat_wanted(const RobotConfig& cfg, const DeviceSet& devices);
std::unique_ptr<Pipeline> make_teach_repeat_pipeline(const PipelineContext& ctx);

class TeachRepeatPipeline final : public Pipeline {
 public:
  explicit TeachRepeatPipeline(const PipelineContext& ctx);
  ~TeachRepeatPipeline() override;
  std::vector<runtime::LoopRunner*> runners() override {
    if (driver_runner_) return {runner_.get(), driver_runner_.get()};
    return {runner_.get()};
  }
  std::vector<runtime::LoopRunner*> watched() override { return runners(); }
  std::string attach_recording(PipelineRecording& rec) override;
  void report(JsonWriter& j, const ReportView& view) const override;

 private:
  void write_teach_map(const TrajectoryLog* truth) const;
  void teach_report(JsonWriter& j, const ReportView& view) const;
  void repeat_report(JsonWriter& j, const ReportView& view) const;

  bool teach_ = false;
  std::string dir_;
  path_following::KeyImageMap map_;  // repeat: the map followed
  std::uint64_t map_bytes_ = 0;
  mutable hal::Mailbox<TeachRepeatStatus> status_;
  mutable TeachRepeatStatus last_;
  hal::ImagePool record_pool_;
  std::size_t frame_bytes_ = 0;
  std::unique_ptr<TeachLoop> teach_loop_;
  std::unique_ptr<RepeatLoop> repeat_loop_;
  std::unique_ptr<runtime::LoopRunner> runner_;
  std::unique_ptr<TruthDriver> driver_;  // simulation: the teacher (truth_driver.hpp)
  std::unique_ptr<runtime::LoopRunner> driver_runner_;
  mutable bool map_written_ = false;
  const TrajectoryLog* truth_ = nullptr;  // the simulated run's truth, for the map's true path
  mutable std::string map_error_;
  mutable std::uint64_t written_bytes_ = 0;
};

}  // namespace robot::app
