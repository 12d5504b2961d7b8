robot_test(articulated_tracking_test SOURCES kinematics_test.cpp tracker_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::estimation_articulated robot::estimation_render robot::runtime)
