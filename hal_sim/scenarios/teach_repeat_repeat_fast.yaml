# The repeat run of teach_repeat at 1.8 m/s on the straight parts, the published system's top speed:
# the repeat cruises at 90 % of limits.max_speed_mps (slower in turns). sim.yaml's base tops out at
# 12 rad/s x 0.1 m = 1.2 m/s, so this run stands for a faster base: wheels to 24 rad/s (2.4 m/s,
# headroom for steering at 1.8 m/s).
name: teach_repeat_repeat_fast
description: Repeat of the teach_repeat route at 1.8 m/s on the straight parts, on a faster base.
extends: teach_repeat_repeat
base:
  max_wheel_rate_radps: 24.0
limits:
  max_speed_mps: 2.0
