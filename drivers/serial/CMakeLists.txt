# Serial transport shared by serial devices (the Xsens MTi).
robot_library(driver_serial SOURCES serial_port.cpp DEPS robot::hal)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
