# Unit tests of the evolver (MAP-Elites, the run loop, the evaluators, the reporter and the
# process's option modules). The core/ tests are in tests/unit/core.
evoloco_add_test(map_elites_test SOURCES map_elites_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(evolver_run_test SOURCES evolver_run_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(progress_publisher_test SOURCES progress_publisher_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(batched_evaluator_test SOURCES batched_evaluator_test.cpp LIBS evolver test_support LABEL unit)
evoloco_add_test(worker_pool_test SOURCES worker_pool_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(rng_test SOURCES rng_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(background_thread_test SOURCES background_thread_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(ensemble_test SOURCES ensemble_test.cpp LIBS evolver test_support LABEL unit)
evoloco_add_test(output_files_test SOURCES output_files_test.cpp LIBS evolver test_support LABEL unit)
evoloco_add_test(map_elites_options_test SOURCES map_elites_options_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(run_config_test SOURCES run_config_test.cpp LIBS evolver LABEL unit)
evoloco_add_test(batch_stream_test SOURCES batch_stream_test.cpp LIBS evolver test_support LABEL unit)
