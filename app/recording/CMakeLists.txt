robot_library(recording
  SOURCES crc32.cpp mcap_writer.cpp mcap_reader.cpp ros_messages.cpp
  DEPS robot::hal)
