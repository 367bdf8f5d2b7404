# Unit tests of core/, one folder per core/ module (srbd, policy, archive, config, robot,
# transport, security, timing).
evoloco_add_test(srbd_model_test SOURCES srbd/srbd_model_test.cpp LIBS core LABEL unit)
evoloco_add_test(gait_descriptor_test SOURCES srbd/gait_descriptor_test.cpp LIBS core LABEL unit)
evoloco_add_test(srbd_config_test SOURCES srbd/srbd_config_test.cpp LIBS core LABEL unit)
evoloco_add_test(leg_model_test SOURCES srbd/leg_model_test.cpp LIBS core test_support LABEL unit)
evoloco_add_test(policy_test SOURCES policy/policy_test.cpp LIBS core LABEL unit)
evoloco_add_test(archive_file_test SOURCES archive/archive_file_test.cpp LIBS core LABEL unit)
evoloco_add_test(config_test SOURCES config/config_test.cpp LIBS core LABEL unit)
evoloco_add_test(option_error_text_test SOURCES config/option_error_text_test.cpp LIBS core
                 LABEL unit)
evoloco_add_test(robot_model_test SOURCES robot/robot_model_test.cpp LIBS core LABEL unit)
evoloco_add_test(lcm_bus_test SOURCES transport/lcm_bus_test.cpp LIBS core LABEL unit)
evoloco_add_test(message_codec_test SOURCES transport/message_codec_test.cpp
                 LIBS core logger_test_samples LABEL unit)
evoloco_add_test(message_auth_test SOURCES security/message_auth_test.cpp
                 LIBS core logger_test_samples LABEL unit)
evoloco_add_test(rate_loop_test SOURCES timing/rate_loop_test.cpp LIBS core LABEL unit)
# Shared contracts and utilities (docs/architecture.md, "Where the shared pieces live").
evoloco_add_test(policy_io_test SOURCES srbd/policy_io_test.cpp LIBS core LABEL unit)
evoloco_add_test(joint_impedance_test SOURCES robot/joint_impedance_test.cpp LIBS core LABEL unit)
evoloco_add_test(monotonic_clock_test SOURCES timing/monotonic_clock_test.cpp LIBS core LABEL unit)
evoloco_add_test(child_process_test SOURCES process/child_process_test.cpp LIBS core LABEL unit)
# No external symbol defined twice in the libraries (an ODR violation no binary may trip yet).
add_test(NAME duplicate_symbols_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-duplicate-symbols
                 ${CMAKE_ARCHIVE_OUTPUT_DIRECTORY})
set_tests_properties(duplicate_symbols_test PROPERTIES LABELS unit TIMEOUT 120)
