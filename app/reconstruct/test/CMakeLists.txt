robot_test(reconstruct_tools_test SOURCES kitti_reconstruction_test.cpp DEPS robot::reconstruct_tools TIMEOUT 300)
target_compile_definitions(reconstruct_tools_test PRIVATE ROBOT_SHARED_DATA_DIR="${ROBOT_SHARED_DATA_DIR}")
