robot_test(socketcan_test SOURCES can_socket_test.cpp DEPS robot::driver_socketcan)
