# FireWire IIDC cameras (FireFly, Marlin) and the Bumblebee2 stereo head. The state machine,
# de-interleave and rectification sit behind the Dc1394Bus seam and are always built and tested;
# the libdc1394 side of the seam only where libdc1394-2 is found (ROBOT_WITH_DC1394).
robot_library(driver_dc1394 SOURCES dc1394_stream.cpp dc1394_camera.cpp stereo_deinterleave.cpp
  rectification_map.cpp bumblebee2_camera.cpp DEPS robot::hal)
find_package(Threads REQUIRED)
target_link_libraries(robot_driver_dc1394 PRIVATE Threads::Threads)
if(ROBOT_WITH_DC1394)
  robot_library(driver_dc1394_bus SOURCES libdc1394_bus.cpp DEPS robot::driver_dc1394
    PRIVATE_DEPS PkgConfig::ROBOT_WITH_DC1394_PC)
endif()
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
