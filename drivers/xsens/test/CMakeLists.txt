robot_test(xsens_test SOURCES xbus_test.cpp mtdata2_test.cpp DEPS robot::driver_xsens)
