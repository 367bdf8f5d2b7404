evoloco_add_test(robot_model_test SOURCES robot_model_test.cpp LIBS core LABEL unit)
evoloco_add_test(config_test SOURCES config_test.cpp LIBS core LABEL unit)
evoloco_add_test(lcmtypes_test SOURCES lcmtypes_test.cpp LIBS lcmtypes LABEL unit)
evoloco_add_test(lcm_bus_test SOURCES lcm_bus_test.cpp LIBS core LABEL unit)
evoloco_add_test(message_codec_test SOURCES message_codec_test.cpp LIBS core logger_test_samples
                 LABEL unit)
evoloco_add_test(message_auth_test SOURCES message_auth_test.cpp LIBS core logger_test_samples
                 LABEL unit)
