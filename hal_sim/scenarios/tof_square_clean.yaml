# tof_square with the ToF data undistorted: how good the registration itself is.
extends: tof_square
name: tof_square_clean
description: tof_square without distortion episodes.
sensors:
  tof:
    episodes: []
