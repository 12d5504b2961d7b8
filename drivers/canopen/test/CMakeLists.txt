robot_test(canopen_test SOURCES cia402_test.cpp sdo_client_test.cpp DEPS robot::driver_canopen)
robot_test(canopen_twin_test SOURCES drive_twin_test.cpp drive_twin_cia301_test.cpp drive_twin_cia402_test.cpp
  wheel_drives_test.cpp wheel_drives_failsafe_test.cpp wheel_drives_variations_test.cpp DEPS robot::driver_canopen robot::hal_sim_twins)
robot_test(canopen_alloc_test SOURCES wheel_drives_alloc_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::driver_canopen robot::hal_sim_twins robot::runtime)
