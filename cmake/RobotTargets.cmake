# Helpers that give every project target the same flags, per target (never global CMAKE_CXX_FLAGS).

function(robot_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
      -Wcast-align -Wunused -Woverloaded-virtual -Wdouble-promotion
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

# robot_test(NAME SOURCES... DEPS ... LABELS ...)
function(robot_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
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
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}" SKIP_RETURN_CODE 77 TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 30)
endfunction()
