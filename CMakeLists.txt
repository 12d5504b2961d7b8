cmake_minimum_required(VERSION 3.25)
project(robotd VERSION 0.1.0 LANGUAGES C CXX)

# Install where the systemd unit and the FHS expect a system daemon (/usr/bin, /etc/robotd), not
# CMake's /usr/local, unless a prefix was given (-DCMAKE_INSTALL_PREFIX=... / --prefix). Before
# GNUInstallDirs, which derives the install directories from it (SYSCONFDIR /etc for /usr).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install path prefix" FORCE)
endif()
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The same floating-point arithmetic on every architecture: GCC fuses a*b+c into one FMA wherever the
# target has it (aarch64 always; x86-64's baseline has none), so the ARM build computed other numbers
# than the x86 build its figures and tolerances were measured on (an attitude test missed its bound by
# 1 %), and a recording replayed on the robot did not reproduce the desktop's run bit for bit.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>
                    $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-ffp-contract=off>)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(RobotTargets)
include(HardwareOptions)
include(NetworkOptions)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
include(RobotOpenCV)
include(StaticDeps)
include(SharedData)

option(ROBOT_BUILD_TESTS "Build the test suite" ON)
option(ROBOT_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

if(ROBOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(drivers)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(hal_sim)
add_subdirectory(app)
add_subdirectory(fuzz)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ROBOT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks disabled")
  endif()
endif()

robot_print_hardware_summary()

# `cpack`: the Debian package (robotd_<version>_<arch>.deb) of the install tree.
include(RobotPackage)
