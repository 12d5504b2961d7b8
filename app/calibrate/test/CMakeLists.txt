robot_test(robot_calibrate_test SOURCES robot_calibrate_test.cpp DEPS robot_test_support LABELS integration)
target_compile_definitions(robot_calibrate_test PRIVATE ROBOT_BIN="$<TARGET_FILE:robot>")
add_dependencies(robot_calibrate_test robot)
