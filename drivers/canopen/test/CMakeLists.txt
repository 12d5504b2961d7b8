robot_test(canopen_test SOURCES cia402_test.cpp sdo_client_test.cpp DEPS robot::driver_canopen)
