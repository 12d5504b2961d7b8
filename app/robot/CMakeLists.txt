add_executable(robot main.cpp)
robot_set_warnings(robot)
target_link_libraries(robot PRIVATE robot::config robot::report)
