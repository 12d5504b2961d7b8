robot_test(moving_objects_tools_test SOURCES robot_homography_test.cpp detect_motion_test.cpp
  DEPS robot::estimation_moving_objects robot::hal_sim robot::config robot_test_support
  LABELS integration TIMEOUT 300)
target_compile_definitions(moving_objects_tools_test PRIVATE ROBOT_BIN="$<TARGET_FILE:robot>" ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(moving_objects_tools_test robot)
