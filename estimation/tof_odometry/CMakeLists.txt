# ToF ego-motion (amplitude features, depth, SVD registration in RANSAC) and its fusion with the
# IMU and the wheels.
robot_library(estimation_tof SOURCES tof_ego_motion.cpp tof_odometry.cpp
  DEPS robot::hal robot::estimation_vision robot::estimation_filters Eigen3::Eigen)
target_compile_options(robot_estimation_tof PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
