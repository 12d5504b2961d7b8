# Visual teach and repeat: the differential tracker (translation, scale, contrast), key-image
# mapping with local 3D geometry, localisation by point transfer along the map.
robot_library(estimation_path_following
  SOURCES image_pyramid.cpp differential_tracker.cpp harris_detector.cpp key_image_map.cpp route_follower.cpp
          two_view_geometry.cpp eight_point_pose.cpp map_builder.cpp
  DEPS robot::estimation_vision Eigen3::Eigen)
target_compile_options(robot_estimation_path_following PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
# The 5-point essential matrix in OpenCV's USAC loop, for the offline teach tool. A library of its
# own, so that robotd (8-point solver) stays free of OpenCV.
if(TARGET OpenCV::calib3d)
  robot_library(estimation_path_teach
    SOURCES relative_pose.cpp
    DEPS robot::estimation_path_following PRIVATE_DEPS OpenCV::calib3d OpenCV::core)
  target_compile_options(robot_estimation_path_teach PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
endif()
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
