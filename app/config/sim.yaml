# The simulated robot that `robotd --sim` runs: a differential-drive base on hal_sim.
# Every key carries its unit; unknown keys and out-of-range values are errors.
robot:
  name: sim-diffbot
  scenario: patrol          # default scenario (hal_sim/scenarios/<name>.yaml): every sensor on

base:
  driver: sim
  wheel_radius_m: 0.1
  wheel_separation_m: 0.45
  max_wheel_rate_radps: 12.0

limits:
  max_speed_mps: 0.6
  max_reverse_speed_mps: 0.0
  max_accel_mps2: 0.5
  max_decel_mps2: 0.8
  max_yaw_rate_radps: 1.2
  max_yaw_accel_radps2: 3.0
  command_timeout_s: 0.25

controller:
  k_distance_per_s: 0.8     # k1: v = k1 * (d - d_desired)
  k_heading_per_s: 2.5      # k2: omega = k2 * phi

odometry:
  slip_variance_per_m: 1.0e-4

loops:
  control: {rate_hz: 100, priority: 80, cpu: -1}
  base_io: {rate_hz: 100, priority: 82, cpu: -1}
  # The IMU loop runs at base_io - 4 on base_io's CPU; every estimator pipeline at `pipelines`
  # (0: normal scheduling, so that an overrunning pipeline never starves the watchdog path).
  pipelines: {priority: 0, cpu: -1}
  housekeeping: {rate_hz: 10}

supervisor:
  watchdog_check_s: 0.5

sim:
  seed: 1
  physics_rate_hz: 1000
  motor_time_constant_s: 0.05
  max_wheel_accel_radps2: 20.0
  wheel_slip_std: 0.02
  # Systematic errors of the base, unknown to the robot's odometry (which uses base: above); all
  # relative (0.01 = 1 %), the _std ones drawn once per seed. systematic_errors: false = exact kinematics.
  systematic_errors: true
  wheel_radius_error: -0.005      # both tyres roll 0.5 % small under load  [-0.1, 0.1]
  wheel_radius_error_std: 0.004   # each wheel's own deviation, 1 sigma     [0, 0.05]
  track_width_error: 0.02         # effective track 2 % wider than nominal  [-0.2, 0.2]
  track_width_error_std: 0.005    #                                         [0, 0.05]
  turn_slip_per_radps: 0.03       # yaw-rate loss 3 % at 1 rad/s (skid)     [0, 0.3]
  max_turn_slip: 0.3              #                                         [0, 0.9]
  encoder_counts_per_rev: 16384
  drive_timeout_s: 0.5
  velocity_noise_radps: 0.01

# Simulated sensors and where they sit on the robot (base_link: x forward, y left, z up; pitch > 0
# tilts down). Scenarios switch on the ones they exercise and may move them.
sensors:
  mono_camera:     # obstacle-detection camera, tilted towards the floor ahead
    enabled: false
    width_px: 640
    height_px: 480
    hfov_deg: 60
    rate_hz: 15
    noise_std: 1.5
    distortion_k1_k2_p1_p2_k3: [-0.12, 0.03, 0.0004, -0.0003, 0.0]
    position_m: [0.20, 0.0, 1.15]
    rpy_deg: [0, 30, 0]
  forward_camera:  # path-following camera
    enabled: false
    width_px: 320
    height_px: 240
    hfov_deg: 70
    rate_hz: 15
    position_m: [0.25, 0.0, 0.65]
    rpy_deg: [0, 0, 0]
  stereo:          # rectified pair for person localisation
    enabled: false
    width_px: 320
    height_px: 240
    hfov_deg: 62
    rate_hz: 12.5
    baseline_m: 0.12
    position_m: [0.22, 0.06, 1.0]
    rpy_deg: [0, 5, 0]
  tof:             # Mesa SR3000
    enabled: false
    width_px: 176
    height_px: 144
    hfov_deg: 47.5
    vfov_deg: 39.6
    rate_hz: 25
    modulation_hz: 20.0e6
    position_m: [0.25, 0.0, 0.45]
    rpy_deg: [0, 10, 0]
  imu:             # Xsens MTi
    enabled: false
    rate_hz: 100
    position_m: [0.0, 0.05, 0.30]
    rpy_deg: [0, 0, 0]
