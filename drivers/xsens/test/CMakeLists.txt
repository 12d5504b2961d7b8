robot_test(xsens_test SOURCES xbus_test.cpp mtdata2_test.cpp sample_time_test.cpp DEPS robot::driver_xsens)
# The driver against the MTi twin on a pty (hal_sim/twins).
robot_test(xsens_mti_test SOURCES xsens_mti_test.cpp xsens_mti_variations_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  DEPS robot::driver_xsens robot::hal_sim_twins)
robot_test(xsens_mti_alloc_test SOURCES xsens_mti_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  $<TARGET_OBJECTS:robot_alloc_hooks> DEPS robot::driver_xsens robot::hal_sim_twins robot::runtime)
# Power cycles of the twin after an hour of simulated uptime; the post-cycle samples drive the
# robot's planar EKF (estimation/filters) to show the fusion keeps advancing.
robot_test(xsens_mti_power_cycle_test SOURCES xsens_mti_power_cycle_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  DEPS robot::driver_xsens robot::hal_sim_twins robot::estimation_filters)
# The MTi twin's rules over its pty, with a bare Xbus master (no driver).
robot_test(mti_twin_test SOURCES mti_twin_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
  DEPS robot::driver_xsens robot::hal_sim_twins)
