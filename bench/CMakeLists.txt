# Google Benchmark binaries; scripts/dev bench runs every bench_* and writes JSON beside the build.
add_executable(bench_runtime runtime_bench.cpp)
robot_set_warnings(bench_runtime)
target_link_libraries(bench_runtime PRIVATE robot::robotd_core benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_render render_bench.cpp)
robot_set_warnings(bench_render)
target_link_libraries(bench_render PRIVATE robot::robotd_core benchmark::benchmark benchmark::benchmark_main)
