# CANopen master pieces for CiA 402 wheel drives (more arrive with the drive master).
robot_library(driver_canopen SOURCES cia402.cpp sdo_client.cpp drive_setup.cpp wheel_drives.cpp DEPS robot::hal robot::driver_socketcan)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
