# Shared vision pieces: SIFT features, descriptor matching, rigid registration.
robot_library(estimation_vision
  SOURCES fast_detector.cpp gaussian_blur.cpp image_pyramid.cpp good_features.cpp pyramidal_lk.cpp sift_detector.cpp descriptor_matcher.cpp rigid_registration.cpp amplitude_image.cpp
  DEPS robot::hal Eigen3::Eigen)
target_compile_options(robot_estimation_vision PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
