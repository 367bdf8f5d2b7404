evoloco_add_test(evolver_process_test SOURCES evolver_process_test.cpp LIBS core LABEL integration
                 NETNS TIMEOUT 300)
