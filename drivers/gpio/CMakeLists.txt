# GPIO: the safety lines (e-stop, enable, motor enable, LED) over an interface with a libgpiod 1.6
# implementation (ROBOT_WITH_GPIOD) and an in-memory emulation used by tests and the simulator.
set(_gpio_sources emulated_lines.cpp safety_io.cpp)
if(ROBOT_WITH_GPIOD)
  list(APPEND _gpio_sources libgpiod_lines.cpp)
endif()
robot_library(driver_gpio SOURCES ${_gpio_sources} DEPS robot::hal)
if(ROBOT_WITH_GPIOD)
  target_link_libraries(robot_driver_gpio PRIVATE PkgConfig::ROBOT_WITH_GPIOD_PC)
endif()
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
