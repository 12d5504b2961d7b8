# The repeat run of teach_repeat at the simulated base's top speed on the straight parts: the
# repeat cruises at 90 % of limits.max_speed_mps (slower in turns). The base's wheels top out at
# 12 rad/s x 0.1 m = 1.2 m/s, so this is 1.08 m/s, not the 1.8 m/s a faster base would allow.
name: teach_repeat_repeat_fast
description: Repeat of the teach_repeat route at the base's top speed on the straight parts.
extends: teach_repeat_repeat
limits:
  max_speed_mps: 1.2
