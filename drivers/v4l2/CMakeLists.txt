# USB cameras through V4L2 memory-mapped streaming. Needs only the kernel's UAPI header, so it is
# always built; the kernel sits behind V4l2Io, which hal_sim's V4l2Emulation also implements.
robot_library(driver_v4l2 SOURCES v4l2_io.cpp v4l2_camera.cpp DEPS robot::hal)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
