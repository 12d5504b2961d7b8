#pragma once
// Every estimator pipeline robotd can run, registered once. Adding a pipeline adds a folder and
// one entry in registry.cpp; nothing else in the core changes.
#include <memory>
#include <vector>

#include "app/robotd/pipelines/pipeline.hpp"

namespace robot::app {

struct PipelineEntry {
  const char* name;
  // Switched on by the robot file and its devices present.
  bool (*wanted)(const RobotConfig& cfg, const DeviceSet& devices);
  std::unique_ptr<Pipeline> (*make)(const PipelineContext& ctx);
  // Its loops' names: report.json has "<name>_loop" for each, null when the pipeline is off.
  std::vector<const char*> loop_names;
  // Its own report keys, null when the pipeline is off.
  std::vector<const char*> report_keys;
};

const std::vector<PipelineEntry>& pipeline_registry();

}  // namespace robot::app
