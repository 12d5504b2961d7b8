# robotd's camera plugins (see camera_plugin_api.hpp): one per large optional library, built where
# the library is found, into lib/robotd/ beside bin/ (installed to <prefix>/lib/robotd), and
# built with robotd. Only the entry points are exported; the driver and its copy of the HAL stay
# private to the plugin.
function(robot_camera_plugin name source)
  add_library(robotd_${name} MODULE ${source})
  robot_set_warnings(robotd_${name})
  target_include_directories(robotd_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(robotd_${name} PRIVATE ${ARGN})
  set_target_properties(robotd_${name} PROPERTIES PREFIX "lib" OUTPUT_NAME robotd_${name}
    CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/robotd)
  target_link_options(robotd_${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
  add_dependencies(robotd robotd_${name})
  install(TARGETS robotd_${name} LIBRARY DESTINATION lib/robotd)
endfunction()

if(ROBOT_WITH_ARAVIS)
  robot_camera_plugin(aravis aravis_plugin.cpp robot::driver_aravis)
endif()
if(ROBOT_WITH_DC1394)
  robot_camera_plugin(dc1394 dc1394_plugin.cpp robot::driver_dc1394_bus)
endif()
