# The moving-object tools of `robot` (homography, stereo, detect-motion): file handling and OpenCV
# I/O here, the method in estimation/moving_objects (robotd never links OpenCV).
robot_library(moving_objects_tools
  SOURCES tool_input.cpp frame_source.cpp homography_command.cpp stereo_command.cpp detect_motion_command.cpp
  DEPS robot::report robot::recording robot::estimation_moving_objects
  PRIVATE_DEPS OpenCV::videoio OpenCV::calib3d OpenCV::imgcodecs OpenCV::imgproc OpenCV::core)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
