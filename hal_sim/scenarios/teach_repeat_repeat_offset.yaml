# The repeat run of teach_repeat started 1.5 m to the side (and 8 deg off), in the repeat's dimmer
# light with the carts crossing: where a robot put down roughly at the start of its route begins.
name: teach_repeat_repeat_offset
description: Repeat of the teach_repeat route from a 1.5 m lateral start offset.
extends: teach_repeat_repeat
sim:
  start_pose: [0.0, 1.5, 0.14]
