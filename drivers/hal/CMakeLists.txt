robot_library(hal SOURCES clock.cpp)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
