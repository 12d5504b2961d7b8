#pragma once
// The "follow" report section and r/follow.png: what the pipeline did (frames, time tracking and
// lost) and, with the simulator's ground truth, how well -- the true distance from the robot to the
// followed person (error from the desired distance after the first 5 s, minimum), the tracked
// position against the true one, the time the track sat on the other person, and the robot's
// footprint touching a person (a ground-truth check of the robot's disc against the people's), and
// whether another person really came between the robot and the followed one inside the camera's
// view (crossing_*: the geometry the wrong-target figure is measured on).
#include <string>
#include <vector>

#include "app/report/json_writer.hpp"
#include "app/robotd/pipelines/person_following/person_following_loop.hpp"
#include "app/robotd/pipelines/pipeline.hpp"
#include "hal_sim/world/actors.hpp"

namespace robot::app {

struct FollowReportInputs {
  const std::vector<FollowFrame>* log = nullptr;
  std::uint64_t frames = 0;
  const PersonFollowingParams* params = nullptr;
  const sim::Actors* actors = nullptr;  // null on the robot
  const PersonFollowingLoop::CorridorStats* corridor = nullptr;  // null: the ranger does not feed the obstacle stop
  double footprint_radius_m = 0.3;
  double person_radius_m = 0.22;
  // The stereo camera's horizontal half view and its pose in base_link (for the crossing figures).
  double camera_half_fov_rad = 0.54;
  double camera_x_m = 0, camera_y_m = 0, camera_yaw_rad = 0;
};

void write_follow_report(JsonWriter& j, const ReportView& view, const FollowReportInputs& in);

}  // namespace robot::app
