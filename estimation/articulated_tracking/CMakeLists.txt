# Model-based tracking of articulated objects: an EKF over joint angles (and unknown link lengths)
# fed by SSD search of templates rendered from the model, with self- and external occlusion.
robot_library(estimation_articulated
  SOURCES arm_model.cpp arm_kinematics.cpp ssd_search.cpp joint_ekf.cpp template_renderer.cpp articulated_tracker.cpp
  DEPS robot::estimation_render Eigen3::Eigen)
target_compile_options(robot_estimation_articulated PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(ROBOT_BUILD_TESTS)
  add_subdirectory(test)
endif()
