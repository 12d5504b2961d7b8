add_subdirectory(runtime)
add_subdirectory(config)
add_subdirectory(recording)
add_subdirectory(bridge)

robot_library(report
  SOURCES report/json_writer.cpp report/canvas.cpp report/plot_frame.cpp report/font5x7.cpp report/process_memory.cpp
  DEPS PNG::PNG)

robot_library(robotd_core
  SOURCES robotd/control_loop.cpp robotd/base_io_loop.cpp robotd/housekeeping_loop.cpp robotd/robot_system.cpp
          robotd/run_report.cpp robotd/trajectory_plot.cpp robotd/sd_notify.cpp robotd/data_paths.cpp
          robotd/stop_signals.cpp robotd/sim_sensor_suite.cpp robotd/sim_config.cpp robotd/recorder_loop.cpp
          robotd/robot_devices.cpp robotd/device_set.cpp robotd/replay_provider.cpp robotd/truth_driver.cpp robotd/pipelines/registry.cpp
          robotd/pipelines/tof_odometry/tof_pipeline_loop.cpp robotd/pipelines/tof_odometry/odometry_fusion_loop.cpp
          robotd/pipelines/tof_odometry/tof_odometry_pipeline.cpp
          robotd/pipelines/scene_reconstruction/scene_reconstruction_loop.cpp
          robotd/pipelines/scene_reconstruction/scene_reconstruction_pipeline.cpp
          robotd/pipelines/teach_repeat/teach_repeat_loop.cpp robotd/pipelines/teach_repeat/teach_repeat_pipeline.cpp
          robotd/pipelines/person_following/person_following_loop.cpp robotd/pipelines/person_following/person_following_pipeline.cpp
          robotd/pipelines/person_following/follow_report.cpp
          robotd/pipelines/arm_tracking/arm_tracking_loop.cpp robotd/pipelines/arm_tracking/arm_tracking_pipeline.cpp
          robotd/operator_reset_server.cpp robotd/status_writer.cpp robotd/camera_drivers.cpp robotd/camera_plugin.cpp
  DEPS robot::runtime robot::config robot::control robot::hal_sim robot::hal_sim_twins robot::report robot::recording
       robot::driver_canopen robot::driver_xsens robot::driver_gpio robot::estimation_tof robot::estimation_scene robot::estimation_moving_objects robot::replay_log robot::bridge)
target_compile_definitions(robot_robotd_core PRIVATE ROBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ROBOT_WITH_GPIOD=$<BOOL:${ROBOT_WITH_GPIOD}>)
# The camera roles' drivers: SR3000 (dlopens libmesasr) and V4L2 in-process; Aravis and dc1394
# through their plugins (app/camera_plugins), so robotd never links their libraries.
target_link_libraries(robot_robotd_core PUBLIC robot::driver_sr3000 robot::driver_v4l2 robot::driver_dc1394 ${CMAKE_DL_LIBS})

add_executable(robotd robotd/main.cpp $<TARGET_OBJECTS:robot_alloc_hooks>)
robot_set_warnings(robotd)
target_link_libraries(robotd PRIVATE robot::robotd_core robot::replay)
# `robotd --version`: the project version and the processor it was built for.
target_compile_definitions(robotd PRIVATE ROBOT_VERSION="${PROJECT_VERSION}" ROBOT_TARGET_ARCH="${CMAKE_SYSTEM_PROCESSOR}")
robot_static_runtime(robotd)
add_subdirectory(camera_plugins)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(robotd/pipelines/scene_reconstruction/test)
endif()
add_dependencies(robotd robot_fake_mesasr)  # the SR3000's HIL twin (lib/fake_mesasr/libmesasr.so)
if(TARGET robotd_ros2)
  add_dependencies(robotd robotd_ros2)  # the ROS 2 link, loaded when switched on (app/bridge/ros2/ros2_plugin_api.hpp)
endif()

add_subdirectory(replay)
add_subdirectory(robot)

# Installation. With the default prefix /usr (top-level CMakeLists.txt) the layout is the FHS one:
#   /usr/bin/{robotd,robot}                    /usr/share/robotd/{config,scenarios}/*.yaml
#   /etc/robotd/robot.yaml (the unit's file)    /usr/share/doc/robotd/README.md
#   /lib/systemd/system/robotd{,-can}.service   /lib/udev/rules.d/60-robotd.rules
#   /usr/lib/sysusers.d/robotd.conf             /usr/libexec/robotd/can-up
#   /usr/share/robotd/network/80-robotd-can0.network
# (systemd's and udev's directories are /lib/... for the prefix /usr, as Debian 12's own packages
# have them; /lib is /usr/lib on a merged /usr.) CPack makes the Debian package of the same tree
# (cmake/RobotPackage.cmake). tests/check_install.sh installs into a temporary DESTDIR and checks
# that the pieces agree; tests/check_deb.sh does the same for the package.
set(ROBOT_CAN_INTERFACE can0 CACHE STRING "CAN interface robotd.service binds to (canopen.interface of the robot file)")
set(ROBOT_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING "systemd system unit directory (relative: under the prefix)")
set(ROBOT_UDEV_RULES_DIR lib/udev/rules.d CACHE STRING "udev rules directory (relative: under the prefix)")
set(ROBOT_SYSUSERS_DIR lib/sysusers.d CACHE STRING "sysusers.d directory (relative: under the prefix)")

install(TARGETS robotd robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/robotd/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/hal_sim/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/robotd/scenarios
  FILES_MATCHING PATTERN "*.yaml")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES systemd/robotd.sysusers DESTINATION ${ROBOT_SYSUSERS_DIR} RENAME robotd.conf)
# robotd.service and /etc/robotd/robot.yaml name other installed files, so they are written at
# install time from the prefix the install uses (`cmake --install build --prefix DIR` included).
install(CODE "
  set(ROBOT_UNIT_TEMPLATE \"${CMAKE_CURRENT_SOURCE_DIR}/systemd/robotd.service.in\")
  set(ROBOT_SYSTEMD_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}/systemd\")
  set(ROBOT_UDEV_RULES \"${CMAKE_CURRENT_SOURCE_DIR}/udev/60-robotd.rules\")
  set(ROBOT_LIBEXECDIR \"${CMAKE_INSTALL_LIBEXECDIR}\")
  set(ROBOT_HIL_YAML \"${CMAKE_CURRENT_SOURCE_DIR}/config/hil.yaml\")
  set(ROBOT_WORK_DIR \"${CMAKE_CURRENT_BINARY_DIR}/install-files\")
  set(ROBOT_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(ROBOT_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")
  set(ROBOT_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(ROBOT_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  set(ROBOT_UNIT_DIR \"${ROBOT_SYSTEMD_UNIT_DIR}\")
  set(ROBOT_UDEV_RULES_DIR \"${ROBOT_UDEV_RULES_DIR}\")
  set(ROBOT_SYSUSERS_DIR \"${ROBOT_SYSUSERS_DIR}\")
  set(ROBOT_CAN_INTERFACE \"${ROBOT_CAN_INTERFACE}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/systemd/install_system_files.cmake\")")

# Offline ToF odometry over recordings (`robot tof-odometry`).
robot_library(tof_tools
  SOURCES tof/tof_recording.cpp tof/tof_odometry_run.cpp tof/tof_plot.cpp
  DEPS robot::replay robot::recording robot::report robot::estimation_tof)

# Offline scene reconstruction (`robot reconstruct`): the estimator beside its baselines and
# OpenCV's pyramidal LK (the peer; robotd itself never links OpenCV).
# (Natively OpenCV core/imgproc/imgcodecs are required; a cross build may lack them, see RobotOpenCV.)
if(TARGET OpenCV::video AND TARGET OpenCV::imgcodecs)
  robot_library(reconstruct_tools
    SOURCES reconstruct/reconstruct_eval.cpp reconstruct/reconstruct_outputs.cpp reconstruct/kitti_sequence.cpp
            reconstruct/reconstruct_command.cpp
    DEPS robot::replay robot::recording robot::report robot::estimation_scene robot::robotd_core robot::control
         OpenCV::video OpenCV::imgcodecs OpenCV::core)
  # Here, not in robot/: a TARGET test there runs before this library exists and was always false.
  target_link_libraries(robot PRIVATE robot::reconstruct_tools)
  target_compile_definitions(robot PRIVATE ROBOT_WITH_RECONSTRUCT=1)
  if(ROBOT_BUILD_TESTS)
    add_subdirectory(reconstruct/test)
  endif()
else()
  message(WARNING "OpenCV video/imgcodecs not found: robot reconstruct is left out")
endif()
# Articulated tracking offline (`robot track-arm`): a recording's arm model, truth and images.
robot_library(track_arm_tools
  SOURCES track_arm/arm_recording.cpp track_arm/track_arm_outputs.cpp track_arm/track_arm_command.cpp
  DEPS robot::recording robot::report robot::config robot::estimation_articulated)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(track_arm/test)
endif()
# Moving-object tools (`robot homography`, `robot stereo`, `robot detect-motion`), with OpenCV
# videoio for the videos and calib3d's findHomography as the peer.
if(TARGET OpenCV::videoio AND TARGET OpenCV::calib3d)
  add_subdirectory(moving_objects)
endif()

# Visual teach and repeat: the map directory (robotd --teach/--repeat and the robot tools), and
# offline (`robot teach`, `robot repeat`, `robot map-info`) image folders and the map plot.
robot_library(path_following_map
  SOURCES path_following/map_directory.cpp
  DEPS robot::estimation_path_following robot::hal_sim yaml-cpp PNG::PNG)
target_link_libraries(robot_robotd_core PUBLIC robot::path_following_map robot::estimation_path_following)
if(TARGET robot_estimation_path_teach)
  robot_library(path_following_tools
    SOURCES path_following/image_sequence.cpp path_following/frame_source.cpp path_following/map_plot.cpp path_following/path_following_commands.cpp
    DEPS robot::path_following_map robot::estimation_path_teach robot::estimation_path_following robot::report robot::hal_sim
         robot::control robot::recording yaml-cpp PNG::PNG)
  if(ROBOT_BUILD_TESTS)
    add_subdirectory(path_following/test)
  endif()
endif()
