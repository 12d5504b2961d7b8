# Helpers that give every project target the same flags, per target (never global CMAKE_CXX_FLAGS).

function(robot_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
      -Wcast-align -Wunused -Woverloaded-virtual
      -Wformat=2 -Werror>)
endfunction()

# robot_library(NAME ALIAS_NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...])
# Creates robot_<NAME> with alias robot::<NAME>. Header-only when no sources are given.
function(robot_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(robot_${name} STATIC ${ARG_SOURCES})
    robot_set_warnings(robot_${name})
    target_include_directories(robot_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(robot_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    set_target_properties(robot_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(robot_${name} INTERFACE)
    target_include_directories(robot_${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(robot_${name} INTERFACE ${ARG_DEPS})
  endif()
  add_library(robot::${name} ALIAS robot_${name})
endfunction()

set(ROBOT_EMULATED_TIMEOUT_SCALE 10 CACHE STRING "Factor on test time limits when tests run under CMAKE_CROSSCOMPILING_EMULATOR")

# robot_test(NAME SOURCES... DEPS ... [LABELS one_label] [TIMEOUT s] [ENV NAME=VALUE] [PREFIX name.])
function(robot_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;ENV;PREFIX" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  robot_set_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  # Under an emulator (qemu-user runs the cross build's tests) code runs 5-15x slower than natively,
  # so a test's time limit, set for a native run, is scaled rather than the test left out.
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${ROBOT_EMULATED_TIMEOUT_SCALE}")
  endif()
  set(_props LABELS "${ARG_LABELS}" SKIP_RETURN_CODE 77 TIMEOUT ${ARG_TIMEOUT})
  if(ARG_ENV)
    list(APPEND _props ENVIRONMENT "${ARG_ENV}")
  endif()
  gtest_discover_tests(${name} PROPERTIES ${_props} TEST_PREFIX "${ARG_PREFIX}" DISCOVERY_TIMEOUT 30)
endfunction()

# robot_tsan_test(NAME SOURCES... DEPS ...): the same test sources built with ThreadSanitizer, so
# the lock-free handoffs are checked for races in every ordinary test run (not only in the tsan
# preset). Skipped inside sanitizer presets, where the flags would clash, and in cross builds: their
# tests run under qemu-user, where ThreadSanitizer's fixed shadow-memory layout cannot be mapped.
function(robot_tsan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(CMAKE_CROSSCOMPILING OR CMAKE_CXX_FLAGS MATCHES "sanitize" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    return()
  endif()
  robot_test(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} LABELS unit PREFIX "tsan."
    ENV "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(${name} PRIVATE -fsanitize=thread)
endfunction()
