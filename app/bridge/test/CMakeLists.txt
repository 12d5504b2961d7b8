robot_test(bridge_test SOURCES message_ring_test.cpp message_ring_alloc_test.cpp live_bus_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::bridge robot::runtime)
# The ring's lock-free handoff under ThreadSanitizer.
robot_tsan_test(bridge_tsan_test
  SOURCES message_ring_test.cpp ${PROJECT_SOURCE_DIR}/app/runtime/alloc_counter.cpp ${PROJECT_SOURCE_DIR}/app/runtime/alloc_counter_state.cpp
  DEPS Threads::Threads)
# The ROS 2 link in one process (names, QoS, bytes unchanged, cmd_vel gate), where Cyclone DDS is built in.
if(ROBOT_WITH_CYCLONEDDS)
  robot_test(bridge_ros2_test SOURCES ros2_server_test.cpp DEPS robot::bridge_ros2 PkgConfig::ROBOT_WITH_CYCLONEDDS_PC)
endif()
