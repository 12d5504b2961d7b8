# Person following, the stop-and-turn case: the person walks ahead, stops for 5 s and turns on the
# spot -- to the side (the silhouette narrows), then round to face the robot -- turns back and walks
# on. A still person makes no motion in the warped difference: the track must hold on appearance
# and stereo. The same world and robot as `follow`, without the crossing person.
name: follow_stop_turn
extends: follow
description: The person stops for 5 s and turns round on the spot, then walks on; stereo 320x240.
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
    # The centimetre legs only turn the person (a leg's direction is the walker's heading).
    - texture: shirt_a
      height_m: 1.78
      speed_mps: 0.8
      path_m: [[2.0, 0.0], [5.0, 0.0], [5.0, 0.01], [4.99, 0.01], [5.0, 0.01], [8.0, 1.5], [8.0, 5.0]]
      pauses_s: [1.0, 1.7, 1.7, 1.6, 0.0, 0.0, 2.0]
