# The live publication layer (the recorder's channels offered to network servers) and the servers.
robot_library(bridge
  SOURCES live_bus.cpp live_servers.cpp
  DEPS robot::config robot::report Threads::Threads)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
