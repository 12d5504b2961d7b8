robot_test(hal_sim_test SOURCES diff_drive_model_test.cpp sim_base_device_test.cpp sim_rng_test.cpp sim_sensors_test.cpp sim_imu_clock_test.cpp
  pedestrian_yielding_test.cpp halt_gap_test.cpp
  DEPS robot::hal_sim robot::control)  # control: the robot's wheel odometry against the simulated base
