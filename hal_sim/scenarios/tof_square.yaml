# ToF ego-motion: a room with posters and a staircase; the robot drives a 1.2 m square while the
# SR3000 (176 x 144 at 25 Hz) and the IMU record. Distortion episodes mimic multipath and flying pixels.
name: tof_square
description: Room with posters and a staircase, 1.2 m square drive, ToF with distortion episodes, IMU.
limits:
  max_speed_mps: 0.3
mission:
  pass_tolerance_m: 0.08
  goal_tolerance_m: 0.04
  waypoints_m: [[1.2, 0.0], [1.2, 1.2], [0.0, 1.2], [0.0, 0.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
sensors:
  tof:
    enabled: true
    episodes:
      - {at_s: 12.0, duration_s: 3.0, kind: multipath, strength: 1.5}
      - {at_s: 30.0, duration_s: 2.0, kind: flying_pixels, strength: 1.0}
  imu: {enabled: true}
world:
  textures:
    floor: {procedural: {seed: 301, base_period_px: 96, octaves: 7, mean: 0.5, contrast: 0.3, speckles: 1000}, texels_per_m: 200}
    wall: {procedural: {seed: 302, base_period_px: 128, octaves: 6, mean: 0.65, contrast: 0.25, speckles: 400, stripes: 2}, texels_per_m: 150}
    stairs: {procedural: {seed: 303, base_period_px: 64, octaves: 6, mean: 0.5, contrast: 0.35, speckles: 500}, texels_per_m: 250}
    ceiling: {procedural: {seed: 304, base_period_px: 200, octaves: 4, mean: 0.8, contrast: 0.1}, texels_per_m: 100}
    baboon: {image: baboon.jpg}
    graf: {image: graf3.png}
    box_scene: {image: box_in_scene.png}
    messi: {image: messi5.jpg}
  floor: {texture: floor, min_m: [-2.5, -2.0], max_m: [4.0, 3.5]}
  ceiling: {texture: ceiling, height_m: 2.5}
  walls:
    - {from_m: [-2.5, -2.0], to_m: [4.0, -2.0], height_m: 2.5, texture: wall}
    - {from_m: [4.0, -2.0], to_m: [4.0, 3.5], height_m: 2.5, texture: wall}
    - {from_m: [4.0, 3.5], to_m: [-2.5, 3.5], height_m: 2.5, texture: wall}
    - {from_m: [-2.5, 3.5], to_m: [-2.5, -2.0], height_m: 2.5, texture: wall}
  posters:
    - {centre_m: [3.99, 0.0, 1.0], size_m: [1.2, 1.0], facing_deg: 180, texture: baboon}
    - {centre_m: [1.0, 3.49, 1.0], size_m: [1.4, 1.0], facing_deg: -90, texture: graf}
    - {centre_m: [-2.49, 1.0, 1.0], size_m: [1.3, 1.0], facing_deg: 0, texture: box_scene}
    - {centre_m: [0.5, -1.99, 1.0], size_m: [1.4, 0.9], facing_deg: 90, texture: messi}
  stairs:
    - {start_m: [2.6, 1.8], direction_deg: 90, steps: 6, rise_m: 0.17, run_m: 0.28, width_m: 1.2, texture: stairs}
  boxes:
    - {centre_m: [2.8, -1.2], size_m: [0.6, 0.6, 0.7], yaw_deg: 20, texture: stairs}
