robot_library(hal SOURCES clock.cpp)
