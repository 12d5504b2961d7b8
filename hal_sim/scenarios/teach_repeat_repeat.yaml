# The repeat run of teach_repeat: the same route, started 0.6 m to the side and 8 deg off, in
# dimmer, shifted light from the start, with the carts crossing.
name: teach_repeat_repeat
description: Repeat of the teach_repeat route with a lateral start offset and an illumination change.
extends: teach_repeat
sim:
  start_pose: [0.0, 0.6, 0.14]
lighting:
  - {at_s: 0.0, gain: 0.7, offset: 18.0}
  - {at_s: 80.0, gain: 0.55, offset: 25.0}
