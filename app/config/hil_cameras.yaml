# Hardware in the loop with the camera drivers: hil.yaml's drivers (CiA 402 wheels over a CAN
# socketpair, Xsens MTi over a pty, GPIO safety lines) plus two camera roles fed by real drivers:
# - tof: the SR3000 driver on hal_sim's fake libmesasr.so (lib/fake_mesasr/ beside robotd's bin/,
#   loaded with dlopen exactly as Mesa's library), whose simulated camera sees the scenario's world,
#   so robotd's ToF odometry runs through the real driver;
# - mono_camera: the Aravis driver (its plugin, lib/robotd/librobotd_aravis.so) on Aravis's fake
#   GigE camera, which must be running first:  arv-fake-gv-camera-0.8 -i 127.0.0.1
#   robotd --config app/config/hil_cameras.yaml --duration 30 --report DIR
# report.json: tof_odometry as with the simulated ToF device, camera_drivers.{tof,mono_camera}
# with the drivers' counters. On the robot, the same sensors sections with hil.enabled false name
# the real camera (sr3000.serial, aravis.camera).
robot:
  name: hil-cameras
  scenario: tof_square      # hal_sim/scenarios/tof_square.yaml: the room the ToF odometry is tested in

hil:
  enabled: true             # devices are twins; the interface, port and chip below are not opened

base:
  driver: cia402
  wheel_radius_m: 0.1
  wheel_separation_m: 0.45
  max_wheel_rate_radps: 12.0

canopen:
  interface: can0           # SocketCAN interface on the robot
  left_node: 1
  right_node: 2
  vendor_id: 0x52425444     # the drives' identity (0x1018 sub 1, 2); robotd refuses another device
  product_code: 0x00000402  #   at the node ID (exit 1). These are the twins'; put your drives' here
  counts_per_motor_rev: 4096
  gear_ratio: 20            # motor revolutions per wheel revolution
  left_sign: 1
  right_sign: -1            # mirrored mounting
  heartbeat_timeout_s: 0.3  # the drives produce a heartbeat every 0.1 s
  tpdo_missed_limit: 5      # SYNC cycles without TPDO before the drive counts as lost
  # What the drives do by themselves when robotd dies (written to them at start-up): they consume
  # robotd's heartbeat (node master_node) and expect an RPDO every cycle; on silence they quick-stop.
  master_node: 127
  master_heartbeat_period_s: 0.05
  master_heartbeat_timeout_s: 0.15
  rpdo_timeout_s: 0.08
  quick_stop_decel_radps2: 50   # wheel; from 0.6 m/s (6 rad/s) to standstill in 0.12 s
  profile_accel_radps2: 60

imu:
  driver: xsens
  port: /dev/ttyUSB0        # FTDI adapter: set its latency_timer to 1 ms (see README.md, "Serial devices")
  baud: 921600
  rate_hz: 100              # mtdata2: a divisor of 400 Hz; legacy_mtdata: 1..400 Hz (skip factor below 100)
  protocol: mtdata2         # legacy_mtdata for the MTi of the 2008 generation
  coordinates: enu          # what the device outputs (enu|ned|nwu; legacy: nwu|ned); samples are REP-103 anyway
  number_format: float32    # float32|fp1220|fp1632|float64 (legacy: no float64)
  orientation_rate_hz: 0    # mtdata2: quaternion rate, a divisor of 400 Hz <= rate_hz; 0: rate_hz

safety_io:
  driver: gpio
  chip: gpiochip0
  estop_line: ESTOP
  estop_pressed_level: low  # normally-closed chain: pressed or a cut wire reads low
  motor_enable_line: MOTOR_EN
  debounce_ms: 20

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
  encoder_counts_per_rev: 16384
  drive_timeout_s: 0.5
  velocity_noise_radps: 0.01

# Simulated sensors and where they sit on the robot (base_link: x forward, y left, z up; pitch > 0
# tilts down). Scenarios switch on the ones they exercise and may move them.
sensors:
  mono_camera:     # here: Aravis's fake GigE camera (its test pattern, not the simulated world)
    enabled: true
    driver: aravis
    aravis: {camera: 127.0.0.1, pixel_format: Mono8, stream_buffers: 8, pool_slots: 4}
    width_px: 320
    height_px: 240
    hfov_deg: 60
    rate_hz: 15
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
  tof:             # Mesa SR3000 through its driver (the scenario switches the role on)
    enabled: false
    driver: sr3000
    sr3000: {library: libmesasr.so, integration_time_ms: 10, amplitude_threshold: 300}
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
