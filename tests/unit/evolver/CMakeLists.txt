# Unit tests of the SRBD model, policy and archive format (core/) and of the evolver.
evoloco_add_test(srbd_model_test SOURCES srbd_model_test.cpp LIBS core LABEL unit)
evoloco_add_test(gait_descriptor_test SOURCES gait_descriptor_test.cpp LIBS core LABEL unit)
evoloco_add_test(policy_test SOURCES policy_test.cpp LIBS core LABEL unit)
evoloco_add_test(archive_file_test SOURCES archive_file_test.cpp LIBS core LABEL unit)
evoloco_add_test(map_elites_test SOURCES map_elites_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(evolver_run_test SOURCES evolver_run_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(progress_publisher_test SOURCES progress_publisher_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(srbd_config_test SOURCES srbd_config_test.cpp LIBS core LABEL unit)
