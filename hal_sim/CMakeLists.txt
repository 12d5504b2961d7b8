robot_library(hal_sim
  SOURCES diff_drive_model.cpp sim_base_device.cpp sim_digital_inputs.cpp sim_world.cpp
          world/world_builder.cpp world/photo_loader.cpp world/actors.cpp
          sensors/sim_camera.cpp sensors/sim_stereo_camera.cpp sensors/sim_tof.cpp sensors/sim_imu.cpp
  DEPS robot::hal robot::estimation_render
  PRIVATE_DEPS PNG::PNG JPEG::JPEG)
# Byte-level twins of real devices, for the drivers' seams (pty, socketpair).
robot_library(hal_sim_twins SOURCES twins/mti_twin.cpp twins/cia402_drive_twin.cpp twins/hil_twins.cpp
  DEPS robot::hal_sim robot::driver_xsens robot::driver_gpio)
# The MTi twin's parts: generations' messages, settings, MTData2 and legacy output, device frames.
target_sources(hal_sim_twins PRIVATE twins/mti_twin_messages.cpp twins/mti_settings.cpp twins/mti_output_configuration.cpp
  twins/mti_legacy_output.cpp twins/mti_device_frames.cpp)

if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
