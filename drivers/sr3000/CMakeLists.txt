# Mesa SR3000 ToF camera through libmesasr, opened with dlopen at run time (never linked: the
# library is not redistributable and the build must not need it).
find_package(Threads REQUIRED)
robot_library(driver_sr3000 SOURCES mesa_library.cpp sr3000_camera.cpp DEPS robot::hal
  PRIVATE_DEPS ${CMAKE_DL_LIBS} Threads::Threads)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
