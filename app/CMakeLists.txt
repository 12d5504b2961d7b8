add_subdirectory(runtime)
add_subdirectory(config)
add_subdirectory(recording)

robot_library(report
  SOURCES report/json_writer.cpp report/canvas.cpp report/plot_frame.cpp report/font5x7.cpp report/process_memory.cpp
  DEPS PNG::PNG)

robot_library(robotd_core
  SOURCES robotd/control_loop.cpp robotd/base_io_loop.cpp robotd/housekeeping_loop.cpp robotd/robot_system.cpp
          robotd/run_report.cpp robotd/trajectory_plot.cpp robotd/sd_notify.cpp robotd/data_paths.cpp
          robotd/stop_signals.cpp robotd/sim_sensor_suite.cpp robotd/sim_config.cpp robotd/recorder_loop.cpp
          robotd/robot_devices.cpp robotd/tof_pipeline_loop.cpp robotd/odometry_fusion_loop.cpp
  DEPS robot::runtime robot::config robot::control robot::hal_sim robot::hal_sim_twins robot::report robot::recording
       robot::driver_canopen robot::driver_xsens robot::driver_gpio robot::estimation_tof)
target_compile_definitions(robot_robotd_core PRIVATE ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ROBOT_WITH_SYSTEMD=$<BOOL:${ROBOT_WITH_SYSTEMD}> ROBOT_WITH_GPIOD=$<BOOL:${ROBOT_WITH_GPIOD}>)
if(ROBOT_WITH_SYSTEMD)
  target_link_libraries(robot_robotd_core PRIVATE PkgConfig::ROBOT_WITH_SYSTEMD_PC)
endif()

add_executable(robotd robotd/main.cpp $<TARGET_OBJECTS:robot_alloc_hooks>)
robot_set_warnings(robotd)
target_link_libraries(robotd PRIVATE robot::robotd_core robot::replay)

add_subdirectory(replay)
add_subdirectory(robot)

install(TARGETS robotd robot RUNTIME DESTINATION bin)
install(DIRECTORY config/ DESTINATION share/robotd/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/hal_sim/scenarios/ DESTINATION share/robotd/scenarios FILES_MATCHING PATTERN "*.yaml")
install(FILES systemd/robotd.service DESTINATION lib/systemd/system)

# Offline ToF odometry over recordings (`robot tof-odometry`).
robot_library(tof_tools
  SOURCES tof/tof_recording.cpp tof/tof_odometry_run.cpp tof/tof_plot.cpp
  DEPS robot::replay robot::recording robot::report robot::estimation_tof)
