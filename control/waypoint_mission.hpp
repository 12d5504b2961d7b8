#pragma once
// A list of waypoints visited in order; intermediate ones are passed within a looser tolerance so
// the robot flows through them, the final one is reached within the tight goal tolerance.
#include <cstddef>
#include <vector>

#include "control/pose2d.hpp"

namespace robot::control {

struct Waypoint {
  double x_m = 0;
  double y_m = 0;
};

struct MissionParams {
  double pass_tolerance_m = 0.25;
  double goal_tolerance_m = 0.05;
};

class WaypointMission {
 public:
  // Copies the waypoints (allocation happens here, never in step).
  void configure(const std::vector<Waypoint>& waypoints, const MissionParams& p);
  void reset() { index_ = 0; done_ = waypoints_.empty(); }
  // Advances past reached waypoints; returns true while there is a goal to drive to.
  bool step(const Pose2d& pose);

  const Waypoint& goal() const { return waypoints_[index_]; }
  bool final_goal() const { return index_ + 1 == waypoints_.size(); }
  bool done() const { return done_; }
  std::size_t reached() const { return done_ ? waypoints_.size() : index_; }
  std::size_t size() const { return waypoints_.size(); }
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;
  MissionParams params_;
  std::size_t index_ = 0;
  bool done_ = true;
};

}  // namespace robot::control
