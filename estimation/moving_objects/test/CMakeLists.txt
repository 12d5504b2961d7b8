robot_test(moving_objects_test SOURCES homography_test.cpp tracker_test.cpp corridor_ranger_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::estimation_moving_objects robot::runtime)
