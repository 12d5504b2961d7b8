robot_library(hal_sim
  SOURCES diff_drive_model.cpp sim_base_device.cpp sim_digital_inputs.cpp sim_world.cpp
  DEPS robot::hal)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
