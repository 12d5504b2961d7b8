robot_test(sr3000_test SOURCES raw_distance_test.cpp DEPS robot::driver_sr3000)
# The driver against hal_sim's fake libmesasr.so, loaded by path like Mesa's library.
robot_test(sr3000_fake_test SOURCES sr3000_fake_test.cpp DEPS robot::driver_sr3000 robot::hal_sim ${CMAKE_DL_LIBS}
  LABELS integration)
target_compile_definitions(sr3000_fake_test PRIVATE FAKE_MESASR_PATH="$<TARGET_FILE:robot_fake_mesasr>")
add_dependencies(sr3000_fake_test robot_fake_mesasr)
robot_test(sr3000_alloc_test SOURCES sr3000_alloc_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::driver_sr3000 robot::hal_sim robot::runtime ${CMAKE_DL_LIBS})
target_compile_definitions(sr3000_alloc_test PRIVATE FAKE_MESASR_PATH="$<TARGET_FILE:robot_fake_mesasr>")
add_dependencies(sr3000_alloc_test robot_fake_mesasr)
