#include "control/waypoint_mission.hpp"

namespace robot::control {

void WaypointMission::configure(const std::vector<Waypoint>& waypoints, const MissionParams& p) {
  waypoints_ = waypoints;
  params_ = p;
  reset();
}

bool WaypointMission::step(const Pose2d& pose) {
  while (!done_) {
    const Waypoint& g = waypoints_[index_];
    const double tol = final_goal() ? params_.goal_tolerance_m : params_.pass_tolerance_m;
    if (distance(pose.x_m, pose.y_m, g.x_m, g.y_m) > tol) return true;
    if (final_goal()) {
      done_ = true;
    } else {
      ++index_;
    }
  }
  return false;
}

}  // namespace robot::control
