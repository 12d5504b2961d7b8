robot_test(bridge_test SOURCES message_ring_test.cpp message_ring_alloc_test.cpp live_bus_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::bridge robot::runtime)
# The ring's lock-free handoff under ThreadSanitizer.
robot_tsan_test(bridge_tsan_test
  SOURCES message_ring_test.cpp ${PROJECT_SOURCE_DIR}/app/runtime/alloc_counter.cpp ${PROJECT_SOURCE_DIR}/app/runtime/alloc_counter_state.cpp
  DEPS Threads::Threads)
