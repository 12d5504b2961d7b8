# robotd's small C/C++ dependencies (yaml-cpp, libpng, libjpeg, zlib, libgpiod) linked from their
# static archives, and libstdc++/libgcc statically into robotd: the dynamic loader then maps libc
# and libm only, and robotd blocks its stop signals (pre-init) about 3 ms after exec instead of
# 5-13 ms — a SIGTERM in that window would kill it without a zero command. libc stays dynamic, so
# dlopen (the SR3000's vendor library) keeps working.
option(ROBOT_LINK_STATIC_DEPS "Link robotd's small dependencies from their static archives (fast start-up)" ON)

# Points an imported target at the static archive `archive` (a file name found like a library).
function(robot_prefer_static target archive)
  if(NOT ROBOT_LINK_STATIC_DEPS OR NOT TARGET ${target})
    return()
  endif()
  find_library(_robot_static_${archive} NAMES ${archive} NO_CACHE)
  set(path "${_robot_static_${archive}}")
  if(NOT path)
    message(STATUS "ROBOT_LINK_STATIC_DEPS: ${archive} not found, ${target} stays shared")
    return()
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set_property(TARGET ${target} PROPERTY INTERFACE_LINK_LIBRARIES "${path}")
    return()
  endif()
  set_property(TARGET ${target} PROPERTY IMPORTED_LOCATION "${path}")
  get_target_property(configs ${target} IMPORTED_CONFIGURATIONS)
  if(configs)
    foreach(c ${configs})
      set_property(TARGET ${target} PROPERTY IMPORTED_LOCATION_${c} "${path}")
    endforeach()
  endif()
endfunction()

robot_prefer_static(yaml-cpp libyaml-cpp.a)
robot_prefer_static(PNG::PNG libpng16.a)
robot_prefer_static(JPEG::JPEG libjpeg.a)
robot_prefer_static(ZLIB::ZLIB libz.a)
robot_prefer_static(PkgConfig::ROBOT_WITH_GPIOD_PC libgpiod.a)

# For robotd itself (not the test binaries): no libstdc++/libgcc_s to map and relocate at start-up.
function(robot_static_runtime target)
  if(ROBOT_LINK_STATIC_DEPS)
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endfunction()
