# The driver's state machine against hal_sim's V4L2 emulation (no camera needed).
robot_test(v4l2_emulation_test SOURCES v4l2_emulation_test.cpp DEPS robot::driver_v4l2 robot::hal_sim_v4l2)
robot_test(v4l2_alloc_test SOURCES v4l2_alloc_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::driver_v4l2 robot::hal_sim_v4l2 robot::runtime)
