robot_library(recording
  SOURCES crc32.cpp mcap_writer.cpp mcap_reader.cpp mcap_summary_check.cpp ros_messages.cpp ros_message_check.cpp safety_inputs_message.cpp
  DEPS robot::hal)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
