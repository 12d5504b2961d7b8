# Articulated tracking: a fixed camera watches a 3-DOF arm (base yaw, shoulder, elbow) move through
# self-occlusion while a post passes in front, and a 2-DOF arm beside it. The robot stands still.
name: arm
description: Fixed camera watching a 3-DOF arm with self-occlusion and a passing occluder, plus a 2-DOF arm.
mission:
  waypoints_m: [[0.0, 0.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
sensors:
  mono_camera: {enabled: true, position_m: [0.0, 0.0, 1.0], rpy_deg: [0, 10, 0], distortion_k1_k2_p1_p2_k3: [0, 0, 0, 0, 0]}
world:
  textures:
    floor: {procedural: {seed: 401, base_period_px: 96, octaves: 6, mean: 0.45, contrast: 0.25, speckles: 800}, texels_per_m: 200}
    wall: {procedural: {seed: 402, base_period_px: 128, octaves: 6, mean: 0.7, contrast: 0.15, speckles: 200}, texels_per_m: 150}
    metal: {procedural: {seed: 403, base_period_px: 16, octaves: 4, mean: 0.35, contrast: 0.45, speckles: 150, stripes: 10}, texels_per_m: 900}
    crate: {procedural: {seed: 404, base_period_px: 40, octaves: 5, mean: 0.6, contrast: 0.35, stripes: 12}, texels_per_m: 500}
  floor: {texture: floor, min_m: [-1.0, -3.0], max_m: [6.0, 3.0]}
  walls:
    - {from_m: [4.0, 3.0], to_m: [4.0, -3.0], height_m: 2.5, texture: wall}
  # The 3-DOF arm spans about 240 px side-on (and 170 px when its yaw turns it 45 degrees);
  # its elbow folds the forearm under the upper arm and the yaw turns faces away (self-occlusion).
  # Both arms end in housings (at the elbow and the tip) that carry features measured from the
  # link's end. A post passes in front of both arms; narrower in the image than either arm, it hides
  # part of an arm at a time (external occlusion).
  arms:
    - base_m: [1.95, 0.1, 0.4]
      base_yaw_deg: 90
      link_lengths_m: [0.45, 0.38]
      link_width_m: 0.07
      texture: metal
      joints:
        - {offset_deg: 0, amplitude_deg: 45, period_s: 9.0}
        - {offset_deg: 40, amplitude_deg: 35, period_s: 5.0, phase_deg: 30}
        - {offset_deg: -60, amplitude_deg: 50, period_s: 3.7, phase_deg: 90}
    - base_m: [2.2, -0.35, 0.35]
      base_yaw_deg: -90
      link_lengths_m: [0.45]
      link_width_m: 0.07
      texture: metal
      joints:
        - {offset_deg: 0, amplitude_deg: 40, period_s: 7.0}
        - {offset_deg: 30, amplitude_deg: 40, period_s: 4.0}
  movers:
    - {from_m: [1.2, -2.5], to_m: [1.2, 2.5], size_m: [0.1, 0.1, 1.5], speed_mps: 0.8, start_s: 4.0, pause_s: 6.0, texture: crate}
