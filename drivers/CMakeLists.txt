# drivers/hal is the floor; device families get a folder each as they arrive.
add_subdirectory(hal)
add_subdirectory(serial)
add_subdirectory(socketcan)
add_subdirectory(xsens)
add_subdirectory(canopen)
add_subdirectory(gpio)
add_subdirectory(aravis)
add_subdirectory(sr3000)
