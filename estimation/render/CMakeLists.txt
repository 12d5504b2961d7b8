robot_library(estimation_render
  SOURCES camera_model.cpp texture.cpp procedural_texture.cpp scene.cpp renderer.cpp
  DEPS Eigen3::Eigen)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
target_compile_options(robot_estimation_render PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
