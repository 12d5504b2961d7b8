# The square mission with the e-stop pressed for a second at t = 5 s: the robot must stop and
# stay stopped (latched) until an operator resets it.
name: estop
description: Square mission with an e-stop press at 5 s; the supervisor latches the stop.
mission:
  waypoints_m: [[3.0, 0.0], [3.0, 2.0], [0.0, 2.0]]
sim:
  estop_events:
    - {at_s: 5.0, duration_s: 1.0}
