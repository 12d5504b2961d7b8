robot_test(path_following_tools_test SOURCES map_directory_test.cpp kitti_teach_repeat_test.cpp mcap_teach_repeat_test.cpp
  DEPS robot::path_following_tools TIMEOUT 300)
target_compile_definitions(path_following_tools_test PRIVATE ROBOT_SHARED_DATA_DIR="${ROBOT_SHARED_DATA_DIR}")
