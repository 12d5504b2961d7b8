# Google Benchmark binaries; scripts/dev bench runs every bench_* and writes JSON beside the build.
add_executable(bench_runtime runtime_bench.cpp)
robot_set_warnings(bench_runtime)
target_link_libraries(bench_runtime PRIVATE robot::robotd_core benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_render render_bench.cpp)
robot_set_warnings(bench_render)
target_link_libraries(bench_render PRIVATE robot::robotd_core benchmark::benchmark benchmark::benchmark_main)

# The ToF pipeline beside OpenCV's SIFT and brute-force matcher (features2d: scripts/packages.txt).
if(TARGET OpenCV::features2d)
  add_executable(bench_tof tof_bench.cpp)
  robot_set_warnings(bench_tof)
  target_link_libraries(bench_tof PRIVATE robot::robotd_core robot::estimation_tof OpenCV::features2d OpenCV::core
                        benchmark::benchmark benchmark::benchmark_main)
  # Open3D's RGB-D odometry as a second peer, when Debian's libopen3d-dev is installed.
  find_package(Open3D CONFIG QUIET)
  if(Open3D_FOUND)
    target_link_libraries(bench_tof PRIVATE Open3D::Open3D)
    target_compile_definitions(bench_tof PRIVATE ROBOT_HAVE_OPEN3D=1)
  else()
    target_compile_definitions(bench_tof PRIVATE ROBOT_HAVE_OPEN3D=0)
  endif()
endif()

# Articulated tracking per frame, and its SSD search beside OpenCV's matchTemplate.
if(TARGET OpenCV::imgproc)
  add_executable(bench_articulated articulated_bench.cpp)
  robot_set_warnings(bench_articulated)
  target_link_libraries(bench_articulated PRIVATE robot::robotd_core robot::estimation_articulated OpenCV::imgproc OpenCV::core
                        benchmark::benchmark benchmark::benchmark_main)
endif()

# The moving-object pipeline per 320 x 240 frame, and its homography beside OpenCV's findHomography.
if(TARGET OpenCV::calib3d)
  add_executable(bench_moving_objects moving_objects_bench.cpp)
  robot_set_warnings(bench_moving_objects)
  target_link_libraries(bench_moving_objects PRIVATE robot::estimation_moving_objects OpenCV::calib3d OpenCV::core
                        benchmark::benchmark benchmark::benchmark_main)
endif()

# Visual teach and repeat per 320 x 240 frame, and the differential tracker per point beside
# OpenCV's pyramidal LK (video module).
if(TARGET OpenCV::video)
  add_executable(bench_path_following path_following_bench.cpp)
  robot_set_warnings(bench_path_following)
  target_link_libraries(bench_path_following PRIVATE robot::estimation_path_following robot::estimation_render OpenCV::video OpenCV::core
                        benchmark::benchmark benchmark::benchmark_main)
endif()

# Scene reconstruction per 640 x 480 frame (robotd's pipeline step, allocations counted by the
# project's hooks), and its guided matching beside OpenCV's pyramidal LK (video module).
if(TARGET OpenCV::video)
  add_executable(bench_scene_reconstruction scene_reconstruction_bench.cpp $<TARGET_OBJECTS:robot_alloc_hooks>)
  robot_set_warnings(bench_scene_reconstruction)
  target_link_libraries(bench_scene_reconstruction PRIVATE robot::robotd_core OpenCV::video OpenCV::core
                        benchmark::benchmark benchmark::benchmark_main)
endif()
