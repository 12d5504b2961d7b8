#pragma once
// The one way an estimator pipeline drives the robot (person following, teach and repeat): it
// publishes a SteeringCommand; the control loop shapes it with the unicycle controller's limits and
// passes it through the safety supervisor like any other command. At most one pipeline steers: it
// claims the steering at start-up, and the control loop then ignores the scenario's waypoints.
#include <cstdint>

#include "app/robotd/claimed_mailbox.hpp"
#include "drivers/hal/time.hpp"

namespace robot::app {

struct SteeringCommand {
  hal::timestamp_ns timestamp_ns = 0;  // stamp of the frame the command was computed from
  double linear_mps = 0.0;             // the wish; control shapes it with the robot's limits
  double angular_radps = 0.0;
  bool hold = true;   // stand still (target lost, not localised, goal reached)
  bool done = false;  // the behaviour has finished (goal reached): the mission is done
};

// Who steers: empty owner() means the waypoint mission does.
using SteeringClaim = ClaimedMailbox<SteeringCommand>;

}  // namespace robot::app
