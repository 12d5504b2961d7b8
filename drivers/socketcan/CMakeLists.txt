# SocketCAN transport shared by CAN devices (the CiA 402 wheel drives).
robot_library(driver_socketcan SOURCES can_socket.cpp DEPS robot::hal)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
