robot_test(path_following_test SOURCES differential_tracker_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::estimation_path_following robot::runtime)
