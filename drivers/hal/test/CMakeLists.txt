robot_test(hal_test SOURCES frame_pool_test.cpp spsc_queue_test.cpp mailbox_test.cpp clock_test.cpp
  DEPS robot::hal Threads::Threads)
robot_tsan_test(hal_tsan_test SOURCES spsc_queue_test.cpp mailbox_test.cpp frame_pool_test.cpp ../clock.cpp
  DEPS Threads::Threads)
