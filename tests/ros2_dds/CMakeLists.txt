# robotd's ROS 2 link checked by a separate Cyclone DDS program (ros2_peer) whose types are compiled
# from the ROS 2 IDL in idl/ by Debian's idlc (cyclonedds-tools) at build time. Built only where
# robotd has the link (ROBOT_WITH_CYCLONEDDS) and idlc is installed.
if(NOT ROBOT_WITH_CYCLONEDDS)
  return()
endif()
find_program(ROBOT_IDLC idlc)
if(NOT ROBOT_IDLC)
  message(STATUS "idlc (cyclonedds-tools) not found: the ROS 2 DDS integration test is not built")
  return()
endif()

set(_idl_root ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/idl_gen)
set(_idl builtin_interfaces/msg/Time std_msgs/msg/Header geometry_msgs/msg/Point geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Vector3 geometry_msgs/msg/Pose geometry_msgs/msg/PoseWithCovariance geometry_msgs/msg/Twist
  geometry_msgs/msg/TwistWithCovariance nav_msgs/msg/Odometry sensor_msgs/msg/Imu)
set(_gen_c "")
foreach(f ${_idl})
  set(_deps ${_idl_root}/${f}.idl)
  # ROS 2's messages are final (plain XCDR1) types: say so, as rosidl does.
  add_custom_command(OUTPUT ${_gen}/${f}.c ${_gen}/${f}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
    COMMAND ${ROBOT_IDLC} -x final -b ${_idl_root} -o ${_gen} -I ${_idl_root} ${_idl_root}/${f}.idl
    DEPENDS ${_deps} VERBATIM)
  list(APPEND _gen_c ${_gen}/${f}.c)
endforeach()
add_executable(ros2_peer ros2_peer.cpp ${_gen_c})
target_include_directories(ros2_peer PRIVATE ${_gen})
target_link_libraries(ros2_peer PRIVATE PkgConfig::ROBOT_WITH_CYCLONEDDS_PC)
set_target_properties(ros2_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

robot_test(robotd_ros2_test SOURCES robotd_ros2_test.cpp DEPS robot_test_support robot::recording LABELS integration TIMEOUT 300)
target_compile_definitions(robotd_ros2_test PRIVATE ROBOTD_BIN="$<TARGET_FILE:robotd>" ROS2_PEER_BIN="$<TARGET_FILE:ros2_peer>"
  ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROBOT_TEST_WITH_FOXGLOVE=$<BOOL:${ROBOT_WITH_FOXGLOVE}>)
add_dependencies(robotd_ros2_test robotd ros2_peer)
