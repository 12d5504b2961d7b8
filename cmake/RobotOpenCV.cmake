# OpenCV modules as imported targets (OpenCV::core, OpenCV::imgcodecs, ...), found from Debian's
# per-module -dev packages; the libopencv-dev meta package (with OpenCVConfig.cmake) drags in VTK
# and much more that robotd never uses, so the project installs only the modules it needs.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
function(robot_find_opencv_module module)
  find_library(OPENCV_${module}_LIBRARY opencv_${module})
  if(OPENCV_INCLUDE_DIR AND OPENCV_${module}_LIBRARY AND NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} UNKNOWN IMPORTED)
    set_target_properties(OpenCV::${module} PROPERTIES IMPORTED_LOCATION ${OPENCV_${module}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
    target_compile_options(OpenCV::${module} INTERFACE -isystem ${OPENCV_INCLUDE_DIR})
  endif()
endfunction()
foreach(m core imgproc imgcodecs features2d calib3d video videoio)
  robot_find_opencv_module(${m})
endforeach()
# Natively core, imgproc and imgcodecs are required (simulator tests, robot reconstruct). A cross
# build needs none of them: robotd never links OpenCV, and the robot tools and tests that do are
# left out with a message. (Debian's :arm64 imgcodecs is not co-installable with the host's: its
# libgdal32 is not Multi-Arch: same. See scripts/packages-cross.txt.)
set(_robot_opencv_required core imgproc imgcodecs)
if(CMAKE_CROSSCOMPILING)
  set(_robot_opencv_required "")
  foreach(m core imgproc imgcodecs features2d calib3d video videoio)
    if(NOT TARGET OpenCV::${m})
      list(APPEND _robot_opencv_missing ${m})
    endif()
  endforeach()
  if(_robot_opencv_missing)
    message(STATUS "Cross build without OpenCV ${_robot_opencv_missing}: the pieces that use them are left out")
  endif()
endif()
foreach(m ${_robot_opencv_required})
  if(NOT TARGET OpenCV::${m})
    message(FATAL_ERROR "OpenCV module ${m} not found: run ./scripts/dev setup (libopencv-${m}-dev)")
  endif()
endforeach()
