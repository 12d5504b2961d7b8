# tof_square with 2 s without any ToF frame (besides the distortion episodes), while turning a
# corner: the fused odometry must carry on on the IMU and the wheels.
extends: tof_square
name: tof_square_blackout
description: tof_square with a 2 s ToF blackout at 20 s.
sensors:
  tof:
    episodes:
      - {at_s: 12.0, duration_s: 3.0, kind: multipath, strength: 1.5}
      - {at_s: 20.0, duration_s: 2.0, kind: blackout}
      - {at_s: 30.0, duration_s: 2.0, kind: flying_pixels, strength: 1.0}
