# What `robot devices` finds (sysfs, and Aravis's GigE discovery where it is built).
robot_library(device_discovery SOURCES device_discovery.cpp)
if(ROBOT_WITH_ARAVIS)
  target_link_libraries(robot_device_discovery PRIVATE PkgConfig::ROBOT_WITH_ARAVIS_PC)
  target_compile_definitions(robot_device_discovery PRIVATE ROBOT_WITH_ARAVIS=1)
else()
  target_compile_definitions(robot_device_discovery PRIVATE ROBOT_WITH_ARAVIS=0)
endif()

add_executable(robot main.cpp sim_preview.cpp mcap_info.cpp hil_twins_command.cpp reset_command.cpp rt_check_command.cpp cpu_load.cpp
                     diff_command.cpp devices_command.cpp)
robot_set_warnings(robot)
target_link_libraries(robot PRIVATE robot::robotd_core robot::replay robot::tof_tools robot::device_discovery
                      robot::track_arm_tools)
# robot reconstruct: linked in app/CMakeLists.txt, where its library is defined (after this folder).
if(TARGET OpenCV::videoio AND TARGET OpenCV::calib3d)
  target_link_libraries(robot PRIVATE robot::moving_objects_tools)
  target_compile_definitions(robot PRIVATE ROBOT_WITH_MOVING_OBJECTS_TOOLS=1)
else()
  message(WARNING "OpenCV videoio/calib3d not found (./scripts/dev setup): robot homography, stereo and detect-motion are left out")
endif()
if(TARGET OpenCV::calib3d)  # robot_path_following_tools (app/CMakeLists.txt) is built then
  target_link_libraries(robot PRIVATE robot::path_following_tools)
  target_compile_definitions(robot PRIVATE ROBOT_WITH_PATH_FOLLOWING=1)
endif()

# robot calibrate (app/calibrate/): chessboard calibration with OpenCV calib3d. Only the offline
# tool links it; robotd never links OpenCV (start-up time).
if(TARGET OpenCV::calib3d)
  robot_library(calibrate_tools
    SOURCES ${PROJECT_SOURCE_DIR}/app/calibrate/chessboard_calibration.cpp ${PROJECT_SOURCE_DIR}/app/calibrate/calibration_yaml.cpp
            ${PROJECT_SOURCE_DIR}/app/calibrate/calibrate_command.cpp
    DEPS robot::report PRIVATE_DEPS OpenCV::calib3d OpenCV::imgcodecs OpenCV::imgproc OpenCV::core)
  target_link_libraries(robot PRIVATE robot::calibrate_tools)
  target_compile_definitions(robot PRIVATE ROBOT_WITH_CALIBRATE=1)
  if(ROBOT_BUILD_TESTS)
    add_subdirectory(${PROJECT_SOURCE_DIR}/app/calibrate/test ${PROJECT_BINARY_DIR}/app/calibrate/test)
  endif()
else()
  message(WARNING "OpenCV calib3d not found (libopencv-calib3d-dev, ./scripts/dev setup): robot calibrate is left out")
endif()
