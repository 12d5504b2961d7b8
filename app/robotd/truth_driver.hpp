#pragma once
// A simulated operator: on a robot a person drives the route with a joystick, looking at the
// robot; in simulation this loop stands for that person. It steers the scenario's waypoints on the
// simulator's true pose (the person's eyes), not on wheel odometry, whose simulated wheel-radius
// and track errors curve the path away from the route (15-70 m off the 150 m teach loop; into the
// corridor's wall 10-18 m on, on some seeds). Used where the drive is not what is tested:
// the teacher of a simulated teach run (the map must be of the route), and a scenario that records
// a dataset (mission.driven_on: ground_truth; the recording must cover the corridor).
// The command goes through the steering mailbox like any pipeline's, so the control loop's limits
// and the safety supervisor still shape it. Nothing of the truth reaches the estimators.
#include <vector>

#include "app/robotd/steering.hpp"
#include "app/runtime/loop_body.hpp"
#include "control/unicycle_controller.hpp"
#include "control/waypoint_mission.hpp"
#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

class TruthDriver final : public runtime::LoopBody {
 public:
  // `truth`: a subscription of the simulator's (SimWorld::add_truth_subscriber, start-up only).
  TruthDriver(hal::Mailbox<sim::GroundTruth>& truth, hal::Mailbox<SteeringCommand>& steering, const std::vector<control::Waypoint>& waypoints,
              const control::MissionParams& mission, const control::UnicycleGains& gains, const control::UnicycleLimits& limits,
              double rate_hz);
  void step(hal::timestamp_ns now) noexcept override;

 private:
  hal::Mailbox<sim::GroundTruth>& truth_;
  hal::Mailbox<SteeringCommand>& steering_;
  control::WaypointMission mission_;
  control::UnicycleController controller_;
  double period_s_;
  sim::GroundTruth last_{};
  bool have_truth_ = false;
};

}  // namespace robot::app
