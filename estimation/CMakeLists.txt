# One folder per estimation method, plus vision/, filters/ and render/, as the issues add them.
add_subdirectory(render)
add_subdirectory(vision)
add_subdirectory(filters)
add_subdirectory(tof_odometry)
add_subdirectory(scene_reconstruction)
add_subdirectory(moving_objects)
add_subdirectory(path_following)
add_subdirectory(articulated_tracking)
