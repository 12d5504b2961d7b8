#include "app/robotd/pipelines/registry.hpp"

#include <cmath>

#include "app/robotd/pipelines/arm_tracking/arm_tracking_pipeline.hpp"
#include "app/robotd/pipelines/person_following/person_following_pipeline.hpp"
#include "app/robotd/pipelines/scene_reconstruction/scene_reconstruction_pipeline.hpp"
#include "app/robotd/pipelines/teach_repeat/teach_repeat_pipeline.hpp"
#include "app/robotd/pipelines/tof_odometry/tof_odometry_pipeline.hpp"

namespace robot::app {

const std::vector<PipelineEntry>& pipeline_registry() {
  static const std::vector<PipelineEntry> entries = {
      {"tof_odometry", &tof_odometry_wanted, &make_tof_odometry_pipeline, {"tof_pipeline", "odometry_fusion"}, {"tof_odometry"}},
      {"scene_reconstruction", &scene_reconstruction_wanted, &make_scene_reconstruction_pipeline, {"scene_reconstruction"},
       {"scene_reconstruction"}},
      {"arm_tracking", &arm_tracking_wanted, &make_arm_tracking_pipeline, {"arm_tracking"}, {"arm_tracking"}},
      {"teach_repeat", &teach_repeat_wanted, &make_teach_repeat_pipeline, {"teach_repeat"}, {"teach", "repeat"}},
      {"person_following", &person_following_wanted, &make_person_following_pipeline, {"person_following"}, {"follow"}},
  };
  return entries;
}

runtime::LoopConfig pipeline_loop_config(const RobotConfig& cfg, const char* name, double rate_hz, bool realtime_critical) {
  runtime::LoopConfig c;
  c.name = name;
  c.rate_hz = rate_hz;
  c.priority = cfg.pipelines.priority;
  c.cpu = cfg.pipelines.cpu;
  c.realtime_critical = realtime_critical;
  c.warmup_cycles = static_cast<std::uint64_t>(std::ceil(rate_hz));  // the first second
  return c;
}

}  // namespace robot::app
