# Fuzz targets. With ROBOT_BUILD_FUZZERS (clang, the `fuzz` preset) each is a libFuzzer binary that
# scripts/dev fuzz runs; in every build each is also a corpus-replay binary the unit suite runs, over
# fuzz/corpus/<name>/ (the seeds and every input that ever crashed a target: regression inputs).
# Each entry: name=library[,library...]; the source is <name>_fuzz.cpp, plus _sources_<name> if set
# (the ToF recording loader sits in a library that also holds the whole offline ToF pipeline).
option(ROBOT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
set(_targets
  xbus=robot::driver_xsens mtdata2=robot::driver_xsens mtdata_legacy=robot::driver_xsens
  canopen=robot::driver_canopen wheel_drives=robot::driver_canopen
  mcap=robot::recording ros_messages=robot::recording replay_log=robot::replay_log
  tof_recording=robot::replay_log,robot::estimation_tof robot_config=robot::config)
set(_sources_tof_recording ${PROJECT_SOURCE_DIR}/app/tof/tof_recording.cpp)
# Coverage instrumentation in the code under test, not only in the target's own file: without it
# libFuzzer sees no edges of the parsers and mutates blindly.
if(ROBOT_BUILD_FUZZERS)
  foreach(lib robot_driver_xsens robot_driver_canopen robot_driver_socketcan robot_recording robot_replay_log robot_config)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
foreach(t ${_targets})
  string(REPLACE "=" ";" parts ${t})
  list(GET parts 0 name)
  list(GET parts 1 libs)
  string(REPLACE "," ";" libs ${libs})
  if(ROBOT_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${name}_fuzz.cpp ${_sources_${name}})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -g)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
  endif()
  if(ROBOT_BUILD_TESTS)
    add_executable(fuzz_replay_${name} ${name}_fuzz.cpp replay_main.cpp ${_sources_${name}})
    robot_set_warnings(fuzz_replay_${name})
    target_link_libraries(fuzz_replay_${name} PRIVATE ${libs})
    set_target_properties(fuzz_replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    add_test(NAME fuzz.corpus_replay.${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.corpus_replay.${name} PROPERTIES LABELS unit)
  endif()
endforeach()
