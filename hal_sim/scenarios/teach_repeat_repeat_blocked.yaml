# The repeat run of teach_repeat with a box left on the route 12 m from the start, which the teach
# run did not see: the repeat steers by the forward camera as always, and the scene reconstruction
# on the mono camera (tilted to the floor ahead) feeds the safety supervisor's obstacle stop, so
# the robot must stop at least 0.3 m short of the box and never touch it. The run ends at the time
# limit with the robot waiting in front of the box.
name: teach_repeat_repeat_blocked
description: Repeat of the teach_repeat route with an untaught box on the path; obstacle stop from the mono camera.
extends: teach_repeat_repeat
sim:
  time_limit_s: 35
estimators:
  scene_reconstruction: true
sensors:
  mono_camera: {enabled: true, vibration_deg: 1.0, pitch_per_accel_deg_per_mps2: 1.5}
world_additions:
  boxes:
    - {centre_m: [12.0, 0.1], size_m: [0.5, 0.6, 0.6], yaw_deg: 8, texture: cart}   # on the path
