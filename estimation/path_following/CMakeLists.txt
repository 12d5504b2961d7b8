# Visual teach and repeat: the differential tracker (translation, scale, contrast), key-image
# mapping with local 3D geometry, localisation by point transfer, and the map directory format.
robot_library(estimation_path_following
  SOURCES image_pyramid.cpp differential_tracker.cpp
  DEPS robot::estimation_vision Eigen3::Eigen)
target_compile_options(robot_estimation_path_following PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
