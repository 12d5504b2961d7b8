robot_test(recording_test SOURCES mcap_reader_test.cpp DEPS robot::recording)
