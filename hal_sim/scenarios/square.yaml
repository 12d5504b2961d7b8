# The default demo mission: a 3 m x 2 m loop, then into the middle of the room.
name: square
description: Waypoint loop around a 3 m x 2 m rectangle ending at its centre.
mission:
  pass_tolerance_m: 0.3
  goal_tolerance_m: 0.05
  waypoints_m: [[3.0, 0.0], [3.0, 2.0], [0.0, 2.0], [0.0, 0.0], [1.5, 1.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
