add_library(robot_test_support STATIC support/run_process.cpp)
target_include_directories(robot_test_support PUBLIC ${PROJECT_SOURCE_DIR})
robot_set_warnings(robot_test_support)

robot_test(app_test
  SOURCES app/config_test.cpp app/json_writer_test.cpp app/canvas_test.cpp app/sd_notify_test.cpp app/watchdog_test.cpp
          app/estop_edge_test.cpp app/steering_test.cpp app/obstacle_stop_test.cpp app/device_readers_test.cpp app/crc32_test.cpp app/hardware_wiring_test.cpp app/imu_config_test.cpp app/loop_placement_test.cpp app/replay_channels_test.cpp app/device_discovery_test.cpp app/operator_reset_test.cpp app/status_writer_test.cpp app/teleop_input_test.cpp app/replay_inputs_test.cpp app/replay_truth_test.cpp app/replay_time_origin_test.cpp app/odometry_fusion_wait_test.cpp app/truth_driver_test.cpp
  DEPS robot::robotd_core robot::device_discovery robot_test_support)
target_compile_definitions(app_test PRIVATE ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ROBOTD_BIN="$<TARGET_FILE:robotd>" ROBOT_BIN="$<TARGET_FILE:robot>")
add_dependencies(app_test robotd robot)

robot_test(robotd_integration_test
  SOURCES integration/robotd_sim_test.cpp integration/robotd_config_errors_test.cpp
          integration/robotd_realtime_test.cpp integration/robot_tool_test.cpp integration/robotd_hil_test.cpp
          integration/tof_odometry_test.cpp integration/robotd_failsafe_test.cpp integration/robotd_reset_test.cpp integration/robotd_signals_test.cpp
          integration/robotd_drive_protocol_test.cpp
          integration/mcap_damage_test.cpp integration/robotd_replay_test.cpp integration/robotd_follow_test.cpp
          integration/robot_reconstruct_test.cpp
  DEPS robot_test_support
  LABELS integration TIMEOUT 300)
target_compile_definitions(robotd_integration_test PRIVATE
  ROBOTD_BIN="$<TARGET_FILE:robotd>" ROBOT_BIN="$<TARGET_FILE:robot>" ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(robotd_integration_test robotd robot)

# The dependency rule of DESIGN.md section 1, checked on every include line.
add_test(NAME architecture.dependency_rule COMMAND ${PROJECT_SOURCE_DIR}/tests/check_dependency_rule.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.dependency_rule PROPERTIES LABELS unit)

# robotd's ROS 2 link seen by a plain Cyclone DDS program built from the ROS 2 IDL (tests/ros2_dds).
add_subdirectory(ros2_dds)

# Our MCAP files read by the independent @mcap/core reader (installed by scripts/dev setup).
add_test(NAME integration.mcap_read_by_mcap_core COMMAND ${PROJECT_SOURCE_DIR}/tests/mcap_js/run_check.sh $<TARGET_FILE:robot>)
set_tests_properties(integration.mcap_read_by_mcap_core PROPERTIES LABELS integration TIMEOUT 300)
# The live view through Foxglove's own client library (tests/foxglove_js): rates, decoding, a client
# that stops reading, teleoperation through the steering timeout. Real-time runs: ~75 s.
if(ROBOT_WITH_FOXGLOVE)
  add_test(NAME integration.foxglove_live_view COMMAND ${PROJECT_SOURCE_DIR}/tests/foxglove_js/run_live_check.sh
    $<TARGET_FILE:robotd> $<TARGET_FILE:robot> ${PROJECT_SOURCE_DIR})
  set_tests_properties(integration.foxglove_live_view PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL TRUE)
endif()

# `cmake --install` into a throw-away DESTDIR: the unit's ExecStart, robot file, CAN device, user
# and udev rules agree with what was installed (app/CMakeLists.txt, app/systemd/, app/udev/).
add_test(NAME integration.install_tree COMMAND ${PROJECT_SOURCE_DIR}/tests/check_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND})
set_tests_properties(integration.install_tree PROPERTIES LABELS integration TIMEOUT 300)

# The udev rules parse, give nothing to the world, and cover the robot's devices (app/udev/).
add_test(NAME deploy.udev_rules COMMAND ${PROJECT_SOURCE_DIR}/tests/check_udev_rules.sh ${PROJECT_SOURCE_DIR}/app/udev/60-robotd.rules)
set_tests_properties(deploy.udev_rules PROPERTIES LABELS unit)
# robotd-can.service's script: the robot file's bit rate and restart-ms, through a stand-in `ip`.
add_test(NAME deploy.can_up COMMAND ${PROJECT_SOURCE_DIR}/tests/check_can_up.sh ${PROJECT_SOURCE_DIR}/app/systemd/robotd-can-up)
set_tests_properties(deploy.can_up PROPERTIES LABELS unit)
# `cpack`'s Debian package: control data, files, the units through systemd-analyze verify; with
# ROBOT_DEB_TEST_ROOT (a throw-away Debian root) installed there and robotd --version run from it.
add_test(NAME integration.deb_package COMMAND ${PROJECT_SOURCE_DIR}/tests/check_deb.sh --build ${PROJECT_BINARY_DIR}
  $ENV{ROBOT_DEB_TEST_ROOT})
set_tests_properties(integration.deb_package PROPERTIES LABELS integration TIMEOUT 600)

# The camera roles' driver keys (sensors.<role>.driver) in the robot file.
robot_test(sensor_driver_config_test SOURCES app/sensor_driver_config_test.cpp DEPS robot::config robot_test_support)
target_compile_definitions(sensor_driver_config_test PRIVATE ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# robotd's camera roles through the SR3000 driver on the fake libmesasr.so and the Aravis driver on
# the fake GigE camera (app/config/hil_cameras.yaml). The fake camera listens on 127.0.0.1:3956:
# one test at a time with the Aravis driver's own tests (RESOURCE_LOCK).
add_executable(robotd_camera_hil_test integration/robotd_camera_hil_test.cpp)
robot_set_warnings(robotd_camera_hil_test)
target_link_libraries(robotd_camera_hil_test PRIVATE robot_test_support GTest::gtest GTest::gtest_main)
set_target_properties(robotd_camera_hil_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_compile_definitions(robotd_camera_hil_test PRIVATE ROBOTD_BIN="$<TARGET_FILE:robotd>" ROBOT_BIN="$<TARGET_FILE:robot>"
  ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROBOTD_PLUGIN_DIR="${PROJECT_BINARY_DIR}/lib/robotd")
add_dependencies(robotd_camera_hil_test robotd robot)
gtest_discover_tests(robotd_camera_hil_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 400
  RESOURCE_LOCK arv_fake_gv_camera)
