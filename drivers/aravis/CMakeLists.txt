# GigE Vision cameras through Aravis: built only where libaravis-0.8 is found (ROBOT_WITH_ARAVIS).
# The Bayer-to-grey and block-id helpers need no Aravis and are always built (and tested).
robot_library(driver_aravis_pixels SOURCES grey_conversion.cpp)
if(ROBOT_WITH_ARAVIS)
  robot_library(driver_aravis SOURCES aravis_camera.cpp DEPS robot::hal robot::driver_aravis_pixels
    PRIVATE_DEPS PkgConfig::ROBOT_WITH_ARAVIS_PC)
endif()
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
