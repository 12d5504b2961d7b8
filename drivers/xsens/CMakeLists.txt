# Xsens MTi over serial: Xbus framing and MTData2 decoding (the driver state machine builds on these).
robot_library(driver_xsens SOURCES xbus.cpp mtdata2.cpp mtdata_legacy.cpp sample_time.cpp xsens_mti.cpp
  output_configuration.cpp legacy_configuration.cpp DEPS robot::hal robot::driver_serial)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
