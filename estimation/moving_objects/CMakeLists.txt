# Moving-object detection from a moving camera (ego-motion homography, warped frame differencing),
# particle-filter tracking with an appearance model, and stereo localisation of the target.
robot_library(estimation_moving_objects
  SOURCES motion_models.cpp robust_motion_estimator.cpp motion_mask.cpp particle_tracker.cpp stereo_localiser.cpp
          block_matcher.cpp ego_motion.cpp moving_object_tracker.cpp corridor_ranger.cpp
  DEPS robot::estimation_vision Eigen3::Eigen)
target_compile_options(robot_estimation_moving_objects PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
