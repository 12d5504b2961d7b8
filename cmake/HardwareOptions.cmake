# One option() per optional hardware library: auto-detected, cleanly off when absent.
# hal_sim needs none of them and is always built.
find_package(PkgConfig QUIET)

set(ROBOT_HARDWARE_LIBS "")

# robot_hardware_option(OPTION PKGCONFIG_NAME DESCRIPTION)
macro(robot_hardware_option opt pcname desc)
  set(_found OFF)
  if(PKG_CONFIG_FOUND)
    # FindPkgConfig remembers a check and never repeats it: forget one that found nothing, so a
    # library installed since is seen.
    if(NOT ${opt}_PC_FOUND)
      unset(__pkg_config_checked_${opt}_PC CACHE)
    endif()
    pkg_check_modules(${opt}_PC QUIET IMPORTED_TARGET ${pcname})
    if(${opt}_PC_FOUND)
      set(_found ON)
    endif()
  endif()
  # An auto-detected option follows the detection, so a library installed after the first configure
  # (scripts/dev setup) turns its driver on in an existing build directory; a value given with -D
  # that differs from the detection stays. (A cache from before this rule has no _AUTO entry: its
  # OFF was the detection's.)
  if(DEFINED CACHE{${opt}} AND NOT "${${opt}}" STREQUAL "${_found}")
    if((DEFINED CACHE{${opt}_AUTO} AND "${${opt}}" STREQUAL "${${opt}_AUTO}") OR
       (NOT DEFINED CACHE{${opt}_AUTO} AND NOT ${opt}))
      set(${opt} ${_found} CACHE BOOL "${desc}" FORCE)
    endif()
  endif()
  option(${opt} "${desc}" ${_found})
  set(${opt}_AUTO ${_found} CACHE INTERNAL "what detection found for ${opt}")
  if(${opt} AND NOT ${opt}_PC_FOUND)
    message(FATAL_ERROR "${opt} is ON but ${pcname} was not found (install its -dev package or pass -D${opt}=OFF)")
  endif()
  list(APPEND ROBOT_HARDWARE_LIBS "${opt}")
endmacro()

robot_hardware_option(ROBOT_WITH_ARAVIS    aravis-0.8    "GigE Vision cameras through Aravis")
robot_hardware_option(ROBOT_WITH_V4L2      libv4l2       "USB cameras through V4L2/libv4l2")
robot_hardware_option(ROBOT_WITH_DC1394    libdc1394-2   "FireWire IIDC cameras through libdc1394")
robot_hardware_option(ROBOT_WITH_LIBUSB    libusb-1.0    "Mesa SR3000 ToF camera over USB")
robot_hardware_option(ROBOT_WITH_GPIOD     libgpiod      "E-stop and enable lines through libgpiod")
# Not hardware, but the same kind of optional library: ROS 2 over DDS (app/bridge/ros2).
robot_hardware_option(ROBOT_WITH_CYCLONEDDS CycloneDDS  "ROS 2 topics over DDS through Eclipse Cyclone DDS")

function(robot_print_hardware_summary)
  foreach(opt ${ROBOT_HARDWARE_LIBS})
    message(STATUS "  ${opt}: ${${opt}}")
  endforeach()
endfunction()
