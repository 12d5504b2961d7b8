robot_test(track_arm_test SOURCES track_arm_test.cpp DEPS robot::config robot::estimation_articulated robot_test_support
  LABELS sim TIMEOUT 300)
target_compile_definitions(track_arm_test PRIVATE ROBOT_BIN="$<TARGET_FILE:robot>" ROBOTD_BIN="$<TARGET_FILE:robotd>")
add_dependencies(track_arm_test robot robotd)
