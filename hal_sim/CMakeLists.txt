robot_library(hal_sim
  SOURCES diff_drive_model.cpp sim_base_device.cpp sim_digital_inputs.cpp sim_world.cpp
          world/world_builder.cpp world/photo_loader.cpp world/actors.cpp world/arm_models.cpp world/collision_monitor.cpp
          world/person_waits.cpp world/pedestrian_yielding.cpp
          sensors/sim_camera.cpp sensors/sim_stereo_camera.cpp sensors/sim_tof.cpp sensors/sim_imu.cpp
  DEPS robot::hal robot::estimation_render robot::estimation_articulated
  PRIVATE_DEPS PNG::PNG JPEG::JPEG)
# Byte-level twins of real devices, for the drivers' seams (pty, socketpair).
robot_library(hal_sim_twins SOURCES twins/mti_twin.cpp twins/cia402_drive_twin.cpp twins/hil_twins.cpp
  DEPS robot::hal_sim robot::driver_xsens robot::driver_gpio)
# The MTi twin's parts: generations' messages, settings, MTData2 and legacy output, device frames.
target_sources(robot_hal_sim_twins PRIVATE twins/mti_twin_messages.cpp twins/mti_settings.cpp twins/mti_output_configuration.cpp
  twins/mti_legacy_output.cpp twins/mti_device_frames.cpp)
# The drive twin's parts: object dictionary, SDO server, PDOs, CiA 402 power state machine.
target_sources(robot_hal_sim_twins PRIVATE twins/drive_twin_objects.cpp twins/drive_twin_sdo.cpp twins/drive_twin_pdo.cpp
  twins/drive_twin_power.cpp)

# A V4L2 capture device behind the V4L2 driver's open/ioctl/mmap/poll seam.
robot_library(hal_sim_v4l2 SOURCES twins/v4l2_emulation.cpp DEPS robot::driver_v4l2)

if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()

# hal_sim's fake libmesasr.so: Mesa's SR3000 C API on the simulated ToF sensor, which
# drivers/sr3000 loads by path with dlopen exactly as it loads Mesa's (lib/fake_mesasr/libmesasr.so).
# Only its SR_* entry points and mesasr_fake_plug are exported; the simulator inside stays private.
add_library(robot_fake_mesasr SHARED mesasr_fake/fake_mesasr.cpp)
robot_set_warnings(robot_fake_mesasr)
# The static archives robotd prefers (cmake/StaticDeps.cmake) are not position independent: the
# shared libpng/libjpeg come first (kept: --no-as-needed) so that the photo loader resolves against them.
find_library(ROBOT_FAKE_MESASR_PNG NAMES libpng16.so png16 png)
find_library(ROBOT_FAKE_MESASR_JPEG NAMES libjpeg.so jpeg)
target_link_libraries(robot_fake_mesasr PRIVATE ${ROBOT_FAKE_MESASR_PNG} ${ROBOT_FAKE_MESASR_JPEG} robot::hal_sim)
set_target_properties(robot_fake_mesasr PROPERTIES OUTPUT_NAME mesasr CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/fake_mesasr)
target_link_options(robot_fake_mesasr PRIVATE -Wl,--no-as-needed -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
