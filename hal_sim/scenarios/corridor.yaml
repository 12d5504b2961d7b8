# Hybrid monocular obstacle detection: an indoor corridor with boxes of 0.25 m to 1 m on the floor,
# some below a 2D laser's scan plane at 0.3 m. Mono camera tilted 30 deg down at 1.15 m; 0.6 m/s.
name: corridor
description: 40 m corridor, textured floor and walls, posters, boxes 0.25-1 m high; mono camera 30 deg down.
limits:
  max_speed_mps: 0.6
mission:
  pass_tolerance_m: 0.4
  goal_tolerance_m: 0.1
  waypoints_m: [[10.0, 0.0], [20.0, 0.0], [30.0, 0.0]]
  # The recording is a dataset for the scene reconstruction, not a test of the drive: the route is
  # steered on the simulator's true pose, standing for an operator with a joystick. On odometry the
  # systematic wheel errors curve the path off the axis (up to 30 degrees by 40 s), to a wall 10-18 m
  # on (seeds 1, 4, 5, 6), and the recording sees little of the corridor.
  driven_on: ground_truth
sim:
  start_pose: [0.0, 0.0, 0.0]
sensors:
  # the body vibrates by about 1 degree in roll and pitch and pitches under acceleration and braking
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
    - {centre_m: [4.0, 0.9], size_m: [0.4, 0.4, 0.25], yaw_deg: 12, texture: box_a}   # below the laser plane
    - {centre_m: [7.5, -0.8], size_m: [0.5, 0.4, 0.5], yaw_deg: -20, texture: box_b}
    - {centre_m: [11.0, 0.7], size_m: [0.35, 0.35, 0.28], yaw_deg: 40, texture: box_b}  # below the laser plane
    - {centre_m: [15.0, -0.6], size_m: [0.6, 0.5, 1.0], yaw_deg: 5, texture: box_a}
    - {centre_m: [19.0, 0.8], size_m: [0.45, 0.45, 0.75], yaw_deg: -35, texture: box_a}
    - {centre_m: [24.0, -0.9], size_m: [0.3, 0.5, 0.26], yaw_deg: 0, texture: box_b}  # below the laser plane
    - {centre_m: [27.0, 0.5], size_m: [0.5, 0.5, 0.6], yaw_deg: 25, texture: box_b}
