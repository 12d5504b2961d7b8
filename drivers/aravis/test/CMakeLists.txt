robot_test(aravis_grey_test SOURCES grey_conversion_test.cpp DEPS robot::driver_aravis_pixels)
if(ROBOT_WITH_ARAVIS)
  # Integration: Aravis's fake GigE camera on 127.0.0.1:3956 (one at a time: RESOURCE_LOCK).
  foreach(t aravis_fake_camera_test aravis_alloc_test)
    add_executable(${t} ${t}.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp)
    robot_set_warnings(${t})
    target_link_libraries(${t} PRIVATE robot::driver_aravis GTest::gtest GTest::gtest_main)
    set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 120
      RESOURCE_LOCK arv_fake_gv_camera)
  endforeach()
  target_sources(aravis_alloc_test PRIVATE $<TARGET_OBJECTS:robot_alloc_hooks>)
  target_link_libraries(aravis_alloc_test PRIVATE robot::runtime)
endif()
