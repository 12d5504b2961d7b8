robot_test(canopen_test SOURCES cia402_test.cpp DEPS robot::driver_canopen)
