robot_test(control_test
  SOURCES diff_drive_kinematics_test.cpp wheel_odometry_test.cpp unicycle_controller_test.cpp
          safety_supervisor_test.cpp waypoint_mission_test.cpp person_follower_test.cpp image_based_steering_test.cpp
  DEPS robot::control)
