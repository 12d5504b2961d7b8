add_executable(robot main.cpp sim_preview.cpp mcap_info.cpp hil_twins_command.cpp reset_command.cpp rt_check_command.cpp cpu_load.cpp diff_command.cpp)
robot_set_warnings(robot)
target_link_libraries(robot PRIVATE robot::robotd_core robot::replay robot::tof_tools robot::reconstruct_tools)
