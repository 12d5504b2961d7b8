# The live publication layer (the recorder's channels offered to network servers) and the servers.
set(_bridge_sources live_bus.cpp live_servers.cpp)
set(_bridge_deps robot::config robot::report Threads::Threads)
if(ROBOT_WITH_FOXGLOVE)
  # websocketpp 0.8 does not compile as C++20: its transport is a C++17 library of its own.
  robot_library(bridge_ws_transport SOURCES foxglove/ws_transport.cpp DEPS Threads::Threads)
  set_target_properties(robot_bridge_ws_transport PROPERTIES CXX_STANDARD 17)
  target_include_directories(robot_bridge_ws_transport SYSTEM PRIVATE ${ROBOT_WEBSOCKETPP_INCLUDE} ${ROBOT_ASIO_INCLUDE})
  list(APPEND _bridge_sources foxglove/foxglove_server.cpp)
  list(APPEND _bridge_deps robot::bridge_ws_transport)
endif()
robot_library(bridge SOURCES ${_bridge_sources} DEPS ${_bridge_deps})
target_compile_definitions(robot_bridge PRIVATE ROBOT_WITH_FOXGLOVE=$<BOOL:${ROBOT_WITH_FOXGLOVE}>)
if(ROBOT_WITH_FOXGLOVE)
  target_include_directories(robot_bridge SYSTEM PRIVATE ${ROBOT_NLOHMANN_INCLUDE})
endif()
# ROS 2 over DDS (app/bridge/ros2) with Cyclone DDS (ROBOT_WITH_CYCLONEDDS, cmake/HardwareOptions.cmake):
# a library (for its tests) and the plugin robotd loads when --ros2 is on (ros2_plugin_api.hpp), so
# robotd itself never maps libddsc and what it drags in.
if(ROBOT_WITH_CYCLONEDDS)
  robot_library(bridge_ros2 SOURCES ros2/ros2_server.cpp ros2/ros2_mapping.cpp ros2/raw_cdr_type.cpp
    DEPS robot::bridge PRIVATE_DEPS PkgConfig::ROBOT_WITH_CYCLONEDDS_PC)
  add_library(robotd_ros2 MODULE ros2/ros2_plugin.cpp)
  robot_set_warnings(robotd_ros2)
  target_include_directories(robotd_ros2 PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(robotd_ros2 PRIVATE robot::bridge_ros2 PkgConfig::ROBOT_WITH_CYCLONEDDS_PC)
  set_target_properties(robotd_ros2 PROPERTIES PREFIX "lib" OUTPUT_NAME robotd_ros2 POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/robotd)
  target_link_options(robotd_ros2 PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
  install(TARGETS robotd_ros2 LIBRARY DESTINATION lib/robotd)
endif()
target_compile_definitions(robot_bridge PRIVATE ROBOT_WITH_ROS2=$<BOOL:${ROBOT_WITH_CYCLONEDDS}>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
