# Person following with someone standing in the way: the followed person walks straight on past a
# second person who stands still just beside the line the robot drives along (their bodies would
# touch the robot's footprint). A still person makes no motion to detect; the stereo corridor
# ranger must see them and the safety supervisor's obstacle stop must halt the robot short of
# them. The same world and robot as `follow`.
name: follow_blocked
extends: follow
description: The followed person walks past someone standing in the robot's path; stereo 320x240.
world:
  textures:
    floor: {procedural: {seed: 201, base_period_px: 128, octaves: 7, mean: 0.45, contrast: 0.28, speckles: 1200}, texels_per_m: 180}
    wall: {procedural: {seed: 202, base_period_px: 200, octaves: 6, mean: 0.6, contrast: 0.25, speckles: 300, stripes: 4}, texels_per_m: 120}
    shirt_a: {procedural: {seed: 203, base_period_px: 24, octaves: 5, mean: 0.3, contrast: 0.4, speckles: 200, stripes: 8}, texels_per_m: 600}
    shirt_b: {procedural: {seed: 204, base_period_px: 32, octaves: 5, mean: 0.7, contrast: 0.3, speckles: 300}, texels_per_m: 600}
    home: {image: home.jpg}
    aero: {image: aero1.jpg}
    leuven: {image: leuvenA.jpg}
  floor: {texture: floor, min_m: [-4.0, -4.0], max_m: [14.0, 12.0]}
  walls:
    - {from_m: [-4.0, -4.0], to_m: [14.0, -4.0], height_m: 3.0, texture: wall}
    - {from_m: [14.0, -4.0], to_m: [14.0, 12.0], height_m: 3.0, texture: wall}
    - {from_m: [14.0, 12.0], to_m: [-4.0, 12.0], height_m: 3.0, texture: wall}
    - {from_m: [-4.0, 12.0], to_m: [-4.0, -4.0], height_m: 3.0, texture: wall}
  posters:
    - {centre_m: [13.99, 2.0, 1.6], size_m: [2.0, 1.5], facing_deg: 180, texture: home}
    - {centre_m: [6.0, 11.99, 1.6], size_m: [2.0, 1.4], facing_deg: -90, texture: aero}
    - {centre_m: [-3.99, 5.0, 1.5], size_m: [1.8, 1.3], facing_deg: 0, texture: leuven}
  people:
    - texture: shirt_a
      height_m: 1.78
      speed_mps: 0.6
      path_m: [[2.0, 0.15], [9.0, 0.15]]
      pauses_s: [1.0, 0.0]
    - texture: shirt_b
      height_m: 1.65
      speed_mps: 1.0
      path_m: [[3.4, -0.28], [3.4, -0.29]]
      pauses_s: [1000.0, 0.0]
