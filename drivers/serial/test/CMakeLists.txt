robot_test(serial_test SOURCES serial_port_test.cpp DEPS robot::driver_serial robot::driver_xsens)
