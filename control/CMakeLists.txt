robot_library(control
  SOURCES diff_drive_kinematics.cpp wheel_odometry.cpp unicycle_controller.cpp safety_supervisor.cpp
          waypoint_mission.cpp person_follower.cpp obstacle_guard.cpp
  DEPS robot::hal Eigen3::Eigen)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
