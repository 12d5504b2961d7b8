# Hybrid monocular scene reconstruction (guided matching, multi-baseline depth, one EKF per
# feature) and the obstacle map built from its points.
robot_library(estimation_scene
  SOURCES scene_reconstructor.cpp guided_matcher.cpp multi_baseline_depth.cpp attitude_correction.cpp obstacle_grid.cpp feature_map_link.cpp
  DEPS robot::estimation_vision robot::estimation_filters robot::estimation_render Eigen3::Eigen)
target_compile_options(robot_estimation_scene PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
