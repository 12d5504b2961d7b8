robot_test(hal_test SOURCES frame_pool_test.cpp spsc_queue_test.cpp mailbox_test.cpp clock_test.cpp
  DEPS robot::hal Threads::Threads)
