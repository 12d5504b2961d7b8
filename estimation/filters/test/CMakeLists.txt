robot_test(filters_test SOURCES planar_velocity_ekf_test.cpp DEPS robot::estimation_filters)
