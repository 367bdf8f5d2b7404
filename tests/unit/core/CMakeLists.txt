evoloco_add_test(robot_model_test SOURCES robot_model_test.cpp LIBS core LABEL unit)
