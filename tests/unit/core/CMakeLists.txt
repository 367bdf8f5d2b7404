evoloco_add_test(robot_model_test SOURCES robot_model_test.cpp LIBS core LABEL unit)
evoloco_add_test(config_test SOURCES config_test.cpp LIBS core LABEL unit)
evoloco_add_test(lcmtypes_test SOURCES lcmtypes_test.cpp LIBS lcmtypes LABEL unit)
evoloco_add_test(lcm_bus_test SOURCES lcm_bus_test.cpp LIBS core LABEL unit)
evoloco_add_test(message_codec_test SOURCES message_codec_test.cpp LIBS core logger_test_samples
                 LABEL unit)
evoloco_add_test(message_auth_test SOURCES message_auth_test.cpp LIBS core logger_test_samples
                 LABEL unit)
# Shared contracts and utilities (docs/architecture.md, "Where the shared pieces live").
evoloco_add_test(policy_io_test SOURCES policy_io_test.cpp LIBS core LABEL unit)
evoloco_add_test(joint_impedance_test SOURCES joint_impedance_test.cpp LIBS core LABEL unit)
evoloco_add_test(monotonic_clock_test SOURCES monotonic_clock_test.cpp LIBS core LABEL unit)
evoloco_add_test(child_process_test SOURCES child_process_test.cpp LIBS core LABEL unit)
# No external symbol defined twice in the libraries (an ODR violation no binary may trip yet).
add_test(NAME duplicate_symbols_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-duplicate-symbols
                 ${CMAKE_ARCHIVE_OUTPUT_DIRECTORY})
set_tests_properties(duplicate_symbols_test PROPERTIES LABELS unit TIMEOUT 120)
