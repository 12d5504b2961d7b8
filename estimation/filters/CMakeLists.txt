# Filters shared by the estimators.
robot_library(estimation_filters SOURCES planar_velocity_ekf.cpp point_feature_ekf.cpp DEPS Eigen3::Eigen)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
