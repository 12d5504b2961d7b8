# corridor_blocked steered by the robot itself: the waypoint mission on its wheel odometry. With the
# simulated base's wheel errors the odometry's heading drifts (up to 0.9 degrees a second on seeds 1
# and 6), the robot turns towards the corridor's left wall, and the obstacle stop halts it there.
name: corridor_blocked_autonomous
description: The corridor with a 0.6 m box on the path 10 m ahead, the mission on odometry; obstacle stop from the mono camera.
extends: corridor_blocked
mission:
  driven_on: odometry
