robot_library(runtime
  SOURCES lateness_histogram.cpp loop_runner.cpp lockstep_executor.cpp realtime_executor.cpp bare_loop.cpp
          thread_setup.cpp alloc_counter.cpp alloc_counter_state.cpp
  DEPS robot::hal Threads::Threads)

# The counting allocator: an object library so its replacements of operator new/malloc always win.
add_library(robot_alloc_hooks OBJECT alloc_hooks.cpp)
robot_set_warnings(robot_alloc_hooks)
target_include_directories(robot_alloc_hooks PUBLIC ${PROJECT_SOURCE_DIR})
add_library(robot::alloc_hooks ALIAS robot_alloc_hooks)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
