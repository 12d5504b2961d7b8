robot_test(runtime_test SOURCES lateness_histogram_test.cpp lockstep_executor_test.cpp realtime_executor_test.cpp bare_loop_test.cpp
  DEPS robot::runtime)

# The allocation-free proof: linked with the counting allocator.
robot_test(allocation_free_test SOURCES allocation_free_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::runtime robot::robotd_core)
robot_tsan_test(runtime_tsan_test
  SOURCES realtime_executor_test.cpp ../realtime_executor.cpp ../loop_runner.cpp ../lateness_histogram.cpp
          ../thread_setup.cpp ../alloc_counter.cpp ../alloc_counter_state.cpp ${PROJECT_SOURCE_DIR}/drivers/hal/clock.cpp
  DEPS Threads::Threads)
# Every allocator entry point is counted exactly once (and the aligned ones keep their errors).
robot_test(alloc_hooks_test SOURCES alloc_hooks_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks> DEPS robot::runtime)
