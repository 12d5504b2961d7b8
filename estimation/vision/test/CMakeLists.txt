if(TARGET OpenCV::imgcodecs)  # SIFT peer and real photographs (a cross build may have no OpenCV)
  robot_test(vision_test SOURCES sift_detector_test.cpp rigid_registration_test.cpp $<TARGET_OBJECTS:robot_alloc_hooks>
    DEPS robot::estimation_vision robot::runtime OpenCV::imgproc OpenCV::imgcodecs OpenCV::core)
endif()
