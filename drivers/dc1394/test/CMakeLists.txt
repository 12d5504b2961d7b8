# The IIDC driver's state machine, the Bumblebee2 de-interleave and rectification against a fake
# of the libdc1394 seam (no FireWire card needed); the rectification also against OpenCV's
# initUndistortRectifyMap and a rendered ground truth.
robot_test(dc1394_deinterleave_test SOURCES stereo_deinterleave_test.cpp DEPS robot::driver_dc1394)
if(TARGET OpenCV::calib3d)
  robot_test(dc1394_rectification_test SOURCES rectification_test.cpp DEPS robot::driver_dc1394 OpenCV::calib3d OpenCV::imgproc OpenCV::core)
  robot_test(dc1394_stream_test SOURCES dc1394_stream_test.cpp DEPS robot::driver_dc1394 OpenCV::calib3d OpenCV::imgproc OpenCV::core)
endif()
robot_test(dc1394_alloc_test SOURCES dc1394_alloc_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
  DEPS robot::driver_dc1394 robot::runtime)
