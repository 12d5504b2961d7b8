# The pipeline's loop step on frames of the corridor scenario, under the allocation-counting hooks.
robot_test(scene_reconstruction_loop_test SOURCES scene_reconstruction_loop_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::robotd_core TIMEOUT 300)
