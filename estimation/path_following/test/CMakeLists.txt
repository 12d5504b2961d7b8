robot_test(path_following_test SOURCES differential_tracker_test.cpp turn_on_spot_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::estimation_path_following robot::runtime)
if(TARGET robot_estimation_path_teach)
  robot_test(path_teach_repeat_test SOURCES teach_repeat_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
    DEPS robot::estimation_path_teach robot::estimation_path_following robot::estimation_render robot::runtime TIMEOUT 300)
endif()
