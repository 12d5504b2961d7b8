# The default demo: a patrol loop through the building that exercises every sensor.
name: patrol
description: Patrol loop through rooms and a corridor with boxes, posters, people; all sensors on.
limits:
  max_speed_mps: 0.6
mission:
  pass_tolerance_m: 0.35
  goal_tolerance_m: 0.05
  waypoints_m: [[6.0, 0.0], [6.0, 4.0], [1.0, 4.5], [0.0, 1.0], [2.0, 0.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
sensors:
  mono_camera: {enabled: true}
  forward_camera: {enabled: true}
  stereo: {enabled: true}
  tof: {enabled: true}
  imu: {enabled: true}
world:
  textures:
    floor: {procedural: {seed: 601, base_period_px: 96, octaves: 7, mean: 0.45, contrast: 0.3, speckles: 1200}, texels_per_m: 200}
    wall: {procedural: {seed: 602, base_period_px: 160, octaves: 6, mean: 0.63, contrast: 0.22, speckles: 500, stripes: 3}, texels_per_m: 150}
    box: {procedural: {seed: 603, base_period_px: 48, octaves: 6, mean: 0.5, contrast: 0.38, speckles: 600}, texels_per_m: 400}
    shirt: {procedural: {seed: 604, base_period_px: 24, octaves: 5, mean: 0.3, contrast: 0.4, stripes: 8}, texels_per_m: 600}
    ceiling: {procedural: {seed: 605, base_period_px: 200, octaves: 4, mean: 0.8, contrast: 0.1}, texels_per_m: 100}
    graf: {image: graf1.png}
    starry: {image: starry_night.jpg}
    baboon: {image: baboon.jpg}
  floor: {texture: floor, min_m: [-2.0, -2.0], max_m: [9.0, 7.0]}
  ceiling: {texture: ceiling, height_m: 2.7}
  walls:
    - {from_m: [-2.0, -2.0], to_m: [9.0, -2.0], height_m: 2.7, texture: wall}
    - {from_m: [9.0, -2.0], to_m: [9.0, 7.0], height_m: 2.7, texture: wall}
    - {from_m: [9.0, 7.0], to_m: [-2.0, 7.0], height_m: 2.7, texture: wall}
    - {from_m: [-2.0, 7.0], to_m: [-2.0, -2.0], height_m: 2.7, texture: wall}
    - {from_m: [3.0, 2.0], to_m: [4.5, 2.0], height_m: 2.7, texture: wall}   # a pillar wall mid-room
  posters:
    - {centre_m: [8.99, 1.0, 1.5], size_m: [1.4, 1.1], facing_deg: 180, texture: graf}
    - {centre_m: [4.0, 6.99, 1.5], size_m: [1.6, 1.2], facing_deg: -90, texture: starry}
    - {centre_m: [-1.99, 3.0, 1.4], size_m: [1.2, 1.0], facing_deg: 0, texture: baboon}
  boxes:
    - {centre_m: [3.5, -1.0], size_m: [0.5, 0.5, 0.3], yaw_deg: 15, texture: box}
    - {centre_m: [7.5, 2.5], size_m: [0.6, 0.6, 0.9], yaw_deg: -10, texture: box}
    - {centre_m: [2.0, 5.5], size_m: [0.8, 0.5, 0.6], yaw_deg: 30, texture: box}
  people:
    - {texture: shirt, height_m: 1.75, speed_mps: 0.7, path_m: [[7.5, 5.5], [7.5, 0.5], [5.0, 5.5]], pauses_s: [0, 2, 2], loop: true}
