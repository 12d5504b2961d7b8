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
foreach(m core imgproc imgcodecs)
  if(NOT TARGET OpenCV::${m})
    message(FATAL_ERROR "OpenCV module ${m} not found: run ./scripts/dev setup (libopencv-${m}-dev)")
  endif()
endforeach()
