robot_test(tof_odometry_test SOURCES tof_ego_motion_test.cpp imu_interval_test.cpp DEPS robot::estimation_tof robot::estimation_render)
