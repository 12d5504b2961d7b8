# The corridor with a box on the path: the robot must slow, stop at least 0.3 m before it and never
# touch it, with the scene reconstruction feeding the safety supervisor's obstacle stop. The mission's
# goal lies behind the box, so the run ends at the time limit with the robot waiting in front of it.
# An operator drives it at the box (the mission steered on the simulator's true pose): what is under
# test is the stop, and on odometry alone the wheel errors of some seeds' bases (1, 6) turn the robot
# into the corridor's wall before it reaches the box. corridor_blocked_autonomous is the same run
# steered on odometry.
name: corridor_blocked
description: The corridor with a 0.6 m box on the path 10 m ahead; obstacle stop from the mono camera.
limits:
  max_speed_mps: 0.6
mission:
  driven_on: ground_truth
  pass_tolerance_m: 0.4
  goal_tolerance_m: 0.1
  waypoints_m: [[14.0, 0.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
  time_limit_s: 40
estimators:
  scene_reconstruction: true
sensors:
  mono_camera: {enabled: true, vibration_deg: 1.0, pitch_per_accel_deg_per_mps2: 1.5}
  imu: {enabled: true}
world:
  textures:
    floor: {procedural: {seed: 101, base_period_px: 96, octaves: 7, mean: 0.42, contrast: 0.30, speckles: 1500, speckle_radius_px: 2}, texels_per_m: 220}
    wall: {procedural: {seed: 102, base_period_px: 160, octaves: 6, mean: 0.62, contrast: 0.22, speckles: 500, stripes: 3}, texels_per_m: 160}
    ceiling: {procedural: {seed: 103, base_period_px: 200, octaves: 4, mean: 0.8, contrast: 0.1, speckles: 100}, texels_per_m: 100}
    box_a: {procedural: {seed: 104, base_period_px: 48, octaves: 6, mean: 0.55, contrast: 0.38, speckles: 600, speckle_radius_px: 2}, texels_per_m: 400}
    box_b: {procedural: {seed: 105, base_period_px: 64, octaves: 6, mean: 0.35, contrast: 0.35, speckles: 400, stripes: 6}, texels_per_m: 400}
    graf: {image: graf1.png}
    building: {image: building.jpg}
    starry: {image: starry_night.jpg}
    fruits: {image: fruits.jpg}
  floor: {texture: floor, min_m: [-3.0, -1.5], max_m: [42.0, 1.5]}
  ceiling: {texture: ceiling, height_m: 2.6}
  walls:
    - {from_m: [-3.0, 1.5], to_m: [42.0, 1.5], height_m: 2.6, texture: wall}
    - {from_m: [42.0, -1.5], to_m: [-3.0, -1.5], height_m: 2.6, texture: wall}
    - {from_m: [42.0, 1.5], to_m: [42.0, -1.5], height_m: 2.6, texture: wall}
    - {from_m: [-3.0, -1.5], to_m: [-3.0, 1.5], height_m: 2.6, texture: wall}
  posters:
    - {centre_m: [6.0, 1.49, 1.5], size_m: [1.0, 0.8], facing_deg: -90, texture: graf}
    - {centre_m: [13.0, -1.49, 1.4], size_m: [1.2, 0.9], facing_deg: 90, texture: building}
    - {centre_m: [21.0, 1.49, 1.5], size_m: [1.1, 0.85], facing_deg: -90, texture: starry}
    - {centre_m: [28.0, -1.49, 1.4], size_m: [1.0, 0.75], facing_deg: 90, texture: fruits}
  boxes:
    - {centre_m: [4.0, 0.9], size_m: [0.4, 0.4, 0.25], yaw_deg: 12, texture: box_a}
    - {centre_m: [7.5, -0.8], size_m: [0.5, 0.4, 0.5], yaw_deg: -20, texture: box_b}
    - {centre_m: [10.0, 0.05], size_m: [0.5, 0.6, 0.6], yaw_deg: 8, texture: box_a}   # on the path
