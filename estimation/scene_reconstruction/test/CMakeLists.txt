robot_test(scene_reconstruction_test SOURCES components_test.cpp reconstructor_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::estimation_scene robot::estimation_render robot::runtime)
