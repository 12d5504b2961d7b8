robot_test(gpio_test SOURCES safety_io_test.cpp DEPS robot::driver_gpio)
