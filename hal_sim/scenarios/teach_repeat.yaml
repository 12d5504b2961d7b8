# Visual teach and repeat: a 150 m outdoor-like loop among textured buildings, seen by the forward
# camera (320 x 240 at 15 Hz, 70 deg, 0.65 m high). The light dims after a minute and carts cross
# the route, as on a repeat run some time after teaching. Start offset for the repeat: sim.start_pose.
name: teach_repeat
description: 150 m loop among textured buildings; illumination change, crossing occluders; forward camera.
limits:
  max_speed_mps: 1.0
mission:
  pass_tolerance_m: 1.0
  goal_tolerance_m: 0.3
  waypoints_m: [[50.0, 0.0], [50.0, 25.0], [0.0, 25.0], [0.0, 0.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
sensors:
  forward_camera: {enabled: true}
  imu: {enabled: true}
world:
  background_albedo: 0.85
  textures:
    ground: {procedural: {seed: 501, base_period_px: 128, octaves: 8, mean: 0.4, contrast: 0.3, speckles: 3000, speckle_radius_px: 2}, texels_per_m: 120}
    facade_a: {procedural: {seed: 502, base_period_px: 64, octaves: 6, mean: 0.55, contrast: 0.3, speckles: 400, stripes: 24}, texels_per_m: 60}
    facade_b: {procedural: {seed: 503, base_period_px: 96, octaves: 6, mean: 0.45, contrast: 0.35, speckles: 600, stripes: 16}, texels_per_m: 60}
    facade_c: {procedural: {seed: 504, base_period_px: 48, octaves: 6, mean: 0.65, contrast: 0.25, speckles: 300, stripes: 30}, texels_per_m: 60}
    cart: {procedural: {seed: 505, base_period_px: 24, octaves: 5, mean: 0.3, contrast: 0.4, stripes: 10}, texels_per_m: 300}
    building: {image: building.jpg}
    home: {image: home.jpg}
    aero: {image: aero3.jpg}
    leuven: {image: leuvenB.jpg}
  floor: {texture: ground, min_m: [-20.0, -20.0], max_m: [70.0, 45.0]}
  boxes:   # buildings on both sides of the loop
    - {centre_m: [10.0, -8.0], size_m: [12.0, 8.0, 9.0], yaw_deg: 0, texture: facade_a}
    - {centre_m: [30.0, -7.0], size_m: [14.0, 6.0, 12.0], yaw_deg: 3, texture: facade_b}
    - {centre_m: [58.0, 5.0], size_m: [7.0, 12.0, 8.0], yaw_deg: 0, texture: facade_c}
    - {centre_m: [57.0, 22.0], size_m: [6.0, 10.0, 14.0], yaw_deg: -4, texture: facade_a}
    - {centre_m: [35.0, 33.0], size_m: [16.0, 7.0, 10.0], yaw_deg: 0, texture: facade_b}
    - {centre_m: [12.0, 32.0], size_m: [12.0, 6.0, 7.0], yaw_deg: 2, texture: facade_c}
    - {centre_m: [-8.0, 18.0], size_m: [7.0, 14.0, 11.0], yaw_deg: 0, texture: facade_a}
    - {centre_m: [-7.0, 2.0], size_m: [6.0, 9.0, 6.0], yaw_deg: 0, texture: facade_b}
    - {centre_m: [25.0, 12.5], size_m: [30.0, 13.0, 5.0], yaw_deg: 0, texture: facade_c}  # the block inside the loop
  posters:
    - {centre_m: [30.0, -3.99, 3.0], size_m: [6.0, 4.0], facing_deg: 90, texture: building}
    - {centre_m: [54.49, 5.0, 2.5], size_m: [5.0, 3.5], facing_deg: 180, texture: home}
    - {centre_m: [35.0, 29.49, 3.0], size_m: [6.0, 4.0], facing_deg: -90, texture: aero}
    - {centre_m: [-4.49, 18.0, 3.0], size_m: [5.0, 4.0], facing_deg: 0, texture: leuven}
  movers:
    - {from_m: [20.0, -3.5], to_m: [20.0, 3.5], size_m: [1.2, 0.6, 1.0], speed_mps: 1.2, start_s: 10.0, pause_s: 20.0, texture: cart}
    - {from_m: [46.0, 15.0], to_m: [54.0, 15.0], size_m: [1.2, 0.6, 1.0], speed_mps: 1.0, start_s: 60.0, pause_s: 30.0, texture: cart}
  lighting:
    - {at_s: 0.0, gain: 1.0, offset: 0.0}
    - {at_s: 60.0, gain: 1.0, offset: 0.0}
    - {at_s: 90.0, gain: 0.65, offset: 12.0}
