# Person following: a person walks ahead of the robot with turns and stops; a second person
# crosses between them. Stereo pair at 12.5 Hz.
name: follow
description: A person walking ahead with turns and stops, a second person crossing; stereo 320x240.
mission:
  pass_tolerance_m: 0.5
  goal_tolerance_m: 0.15
  waypoints_m: [[4.0, 0.0], [7.0, 1.0], [9.0, 4.0], [6.0, 7.0]]
sim:
  start_pose: [0.0, 0.0, 0.0]
# The person-following pipeline steers (the waypoints are not driven); a walker at 0.8 m/s needs
# more than the default 0.6 m/s.
estimators:
  person_following: true
limits:
  max_speed_mps: 1.0
  # The follower backs off a person nearer than the desired 2 m (one who stops dead in front of
  # the decelerating robot, or steps towards it); slowly: the camera does not see behind the robot.
  max_reverse_speed_mps: 0.3
sensors:
  stereo: {enabled: true}
  imu: {enabled: true}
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
      speed_mps: 0.8
      path_m: [[2.0, 0.0], [5.5, 0.0], [8.5, 1.5], [10.0, 4.5], [7.5, 8.0]]
      pauses_s: [1.0, 0.0, 3.0, 0.0, 2.0]
    # Crosses between the robot and the followed person, inside the camera's view, while the
    # latter stands at (8.5, 1.5) (9.6-12.6 s): follow.crossing_in_view_s, crossing_occluding_s.
    - texture: shirt_b
      height_m: 1.65
      speed_mps: 1.1
      start_s: 6.0
      path_m: [[10.33, -3.73], [5.2, 6.5]]
