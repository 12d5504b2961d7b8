# The arm scenario with robotd's arm tracking pipeline on (estimators.arm_tracking): the 3-DOF arm
# tracked on every mono camera frame; report.json's arm_tracking section and arm_tracking_loop.
# Not recordable while the pipeline reads the camera (use `robot sim arm --out` and `robot track-arm`).
name: arm_tracking
extends: arm
estimators:
  arm_tracking: true
  arm_tracking_arm: 0
