robot_test(render_test SOURCES camera_model_test.cpp renderer_test.cpp texture_test.cpp DEPS robot::estimation_render)
